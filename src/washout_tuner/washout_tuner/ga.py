"""The genetic algorithm (DEAP): bounded real genes, elitism, constraints, checkpoints.

Operators from DEAP's tools: tournament selection (size 3), simulated binary crossover
and polynomial mutation, both bounded to [0, 1] (Deb & Agrawal 1995; as in DEAP's NSGA-II
example).  Fitness is the pair (violation, J) minimised lexicographically, which is Deb's
constraint rule: any feasible candidate beats any infeasible one, infeasible ones are
ranked by how far outside the workspace they go, feasible ones by J.  The best
``elite`` candidates pass unchanged to the next generation.  The whole state (population,
hall of fame, log, random generator, the scores given so far) is written to
``checkpoint.pkl`` after every generation, atomically, so a killed run resumes losing at
most the generation under way.

A candidate whose genes the run has scored already is not scored again: crossover of two
equal parents and a mutation that moved no gene both clear DEAP's fitness while leaving
the genes as they were (a fifth of the demo's MPC candidates, 17 of 80, measured
2026-12-24), and the chain is deterministic, each candidate's score its own whatever
else is in its batch, so the score it had stands.
"""
from __future__ import annotations

import os
import pickle
import random
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable

import numpy as np
from deap import base, creator, tools

if not hasattr(creator, 'WashoutFitness'):
    creator.create('WashoutFitness', base.Fitness, weights=(-1.0, -1.0))
    creator.create('WashoutIndividual', list, fitness=creator.WashoutFitness)


# A generation's candidates live as DEAP individuals (1.2 kB each with 17 genes): 1e8 of
# them grew the process by 130 MB/s towards 120 GB on a 24 GiB machine (watched for 20 s,
# 2026-12-24).
MAX_POPULATION = 100_000


@dataclass(frozen=True)
class GaSettings:
    population: int = 20
    generations: int = 10
    crossover: float = 0.8      # probability a pair is crossed
    mutation: float = 0.3       # probability an individual is mutated
    eta_crossover: float = 15.0
    eta_mutation: float = 20.0
    elite: int = 2
    tournament: int = 3
    seed: int = 1

    def validate(self) -> None:
        if self.population < 4 or self.generations < 1:
            raise ValueError('need a population of at least 4 and at least 1 generation')
        if self.population > MAX_POPULATION:
            raise ValueError(f'a population of at most {MAX_POPULATION} (each generation '
                             'is held in memory, about 1.2 kB a candidate: a wider search '
                             'is more generations)')
        if not (0 <= self.crossover <= 1 and 0 <= self.mutation <= 1):
            raise ValueError('crossover and mutation are probabilities in [0, 1]')
        if not 0 <= self.elite < self.population:
            raise ValueError('elite must be in [0, population)')


@dataclass
class GenerationLog:
    generation: int
    best_j: float
    mean_j: float
    best_violation: float
    feasible: int
    evaluations: int          # candidates scored (repeats of earlier genes not counted)
    seconds: float
    repeats: int = 0          # candidates whose genes had a score already: it stands


def _progress(log: GenerationLog, total: int, stream=sys.stderr) -> None:
    width = 30
    done = int(width * log.generation / total)
    tty = stream.isatty()
    stream.write(f'{chr(13) if tty else ""}gen {log.generation:3d}/{total} [{"#" * done}{"." * (width - done)}] '
                 f'best J {log.best_j:10.4g}  mean J {log.mean_j:10.4g}  '
                 f'feasible {log.feasible:3d}  {log.seconds:6.1f} s')
    if log.generation == total or not tty:
        stream.write('\n')
    stream.flush()


def run(score: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]],
        n_genes: int, settings: GaSettings, checkpoint: Path, resume: bool = False,
        seed_individuals: list[np.ndarray] | None = None, config: dict | None = None,
        progress: bool = True) -> tuple[list, list[GenerationLog]]:
    """Evolve; returns (hall of fame (best first), log).  ``score`` maps a population
    (N, n_genes) to (violation, J, J per scenario)."""
    settings.validate()
    config = {**(config or {}), 'settings': asdict(settings), 'n_genes': n_genes}
    tb = base.Toolbox()
    tb.register('mate', tools.cxSimulatedBinaryBounded, eta=settings.eta_crossover,
                low=0.0, up=1.0)
    tb.register('mutate', tools.mutPolynomialBounded, eta=settings.eta_mutation, low=0.0,
                up=1.0, indpb=1.0 / n_genes)
    tb.register('select', tools.selTournament, tournsize=settings.tournament)
    t_start = time.monotonic()

    scored: dict[tuple[float, ...], tuple[float, float]] = {}   # genes → (violation, J)

    def evaluate(individuals: list) -> tuple[int, int]:
        """Scores the individuals without a fitness; (scored, repeats of known genes)."""
        todo = [ind for ind in individuals if not ind.fitness.valid]
        new = list({tuple(ind): None for ind in todo if tuple(ind) not in scored})
        if new:
            # DEAP's operators draw from the global random module; keep whatever the
            # evaluator does (a Dask client does draw from it) out of the GA's stream, so
            # that a seed gives one result whatever evaluates the candidates.
            state = random.getstate()
            violation, j, _ = score(np.array(new, dtype=float))
            random.setstate(state)
            scored.update((g, (float(v), float(jj))) for g, v, jj in zip(new, violation, j))
        for ind in todo:
            ind.fitness.values = scored[tuple(ind)]
        return len(new), len(todo) - len(new)

    if resume:
        state = _load(checkpoint, config)
        pop, hof, logs = state['population'], state['hof'], state['logs']
        random.setstate(state['random'])
        # older checkpoints did not keep the memo: their population and hall of fame are
        # scored genes too
        scored.update(state.get('scored', {}))
        scored.update((tuple(ind), ind.fitness.values) for ind in list(pop) + list(hof))
        start = state['generation'] + 1
        t_start -= logs[-1].seconds if logs else 0.0
    else:
        random.seed(settings.seed)
        pop = [creator.WashoutIndividual(random.random() for _ in range(n_genes))
               for _ in range(settings.population)]
        for i, s in enumerate(seed_individuals or []):
            if i < len(pop):
                pop[i] = creator.WashoutIndividual(float(v) for v in s)
        hof = tools.HallOfFame(max(1, settings.elite))
        n_eval = evaluate(pop)
        hof.update(pop)
        logs = [_log(0, pop, *n_eval, time.monotonic() - t_start)]
        _save(checkpoint, 0, pop, hof, logs, config, scored)
        start = 1
        if progress:
            _progress(logs[-1], settings.generations)
    for gen in range(start, settings.generations + 1):
        elite = [tb.clone(ind) for ind in tools.selBest(pop, settings.elite)]
        offspring = [tb.clone(ind) for ind in tb.select(pop, len(pop) - settings.elite)]
        for a, b in zip(offspring[::2], offspring[1::2]):
            if random.random() < settings.crossover:
                tb.mate(a, b)
                del a.fitness.values, b.fitness.values
        for ind in offspring:
            if random.random() < settings.mutation:
                tb.mutate(ind)
                del ind.fitness.values
        n_eval = evaluate(offspring)
        pop = elite + offspring
        hof.update(pop)
        logs.append(_log(gen, pop, *n_eval, time.monotonic() - t_start))
        _save(checkpoint, gen, pop, hof, logs, config, scored)
        if progress:
            _progress(logs[-1], settings.generations)
    return list(hof), logs


def _load(checkpoint: Path, config: dict) -> dict:
    """The state a run of this ``config`` saved in ``checkpoint``.  A file that is not one
    (empty, cut short by a full disk, another file of that name) is a ValueError with the
    reason, and is left as it is."""
    if not checkpoint.exists():
        raise FileNotFoundError(f'{checkpoint}: no checkpoint to resume from')
    try:
        with open(checkpoint, 'rb') as f:
            state = pickle.load(f)
        keys = ('config', 'population', 'hof', 'logs', 'random', 'generation')
        if not isinstance(state, dict) or not all(k in state for k in keys):
            raise ValueError('not the state of a tuning')
        if not isinstance(state.get('scored', {}), dict):
            raise ValueError('its scores are not a table of genes')
    except (pickle.UnpicklingError, EOFError, ValueError, TypeError, AttributeError,
            ImportError, IndexError, KeyError) as exc:
        raise ValueError(f'{checkpoint}: not a checkpoint of tune ({str(exc) or type(exc).__name__}'
                         '); start afresh with another --out') from None
    if state['config'] != config:
        raise ValueError(f'{checkpoint} was written by a run with other settings, bags '
                         'or genes; start afresh (without --resume) or use the same ones')
    return state


def _log(gen: int, pop: list, n_eval: int, repeats: int, seconds: float) -> GenerationLog:
    vals = np.array([ind.fitness.values for ind in pop])
    feasible = vals[:, 0] == 0.0
    best = tools.selBest(pop, 1)[0].fitness.values
    mean_j = float(vals[feasible, 1].mean()) if feasible.any() else float('nan')
    return GenerationLog(gen, float(best[1]), mean_j, float(best[0]), int(feasible.sum()),
                         n_eval, seconds, repeats)


def _save(path: Path, gen: int, pop: list, hof, logs: list, config: dict,
          scored: dict) -> None:
    tmp = path.with_name(path.name + '.tmp')
    with open(tmp, 'wb') as f:
        pickle.dump({'generation': gen, 'population': pop, 'hof': hof, 'logs': logs,
                     'random': random.getstate(), 'config': config, 'scored': scored}, f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
