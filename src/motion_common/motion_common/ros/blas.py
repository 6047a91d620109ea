"""Import this before numpy in a node: one OpenBLAS thread per process.

The cores work on small matrices, and OpenBLAS worker threads spin between calls: with two
threads the platform node idled at 115 % of a core, with one at 30 % (measured).  A user's
own OPENBLAS_NUM_THREADS wins.
"""
import os

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
