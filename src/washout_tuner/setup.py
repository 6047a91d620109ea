"""Build description of the washout_tuner ament_python package."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'washout_tuner'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Motion cueing maintainers',
    maintainer_email='maintainers@motion-cueing.org',
    description='Scenario bags, offline and live evaluation, and genetic tuning of the washout parameters.',
    license='Apache-2.0',
    entry_points={'console_scripts': ['make_bags = washout_tuner.make_bags:main', 'evaluate = washout_tuner.cli:evaluate_main', 'tune = washout_tuner.cli:tune_main', 'play = washout_tuner.bag_nodes:play_main', 'record = washout_tuner.bag_nodes:record_main', 'latency = washout_tuner.latency:main', 'latency_relay = washout_tuner.latency_relay:main', 'variants = washout_tuner.variants:main', 'variants_diff = washout_tuner.variant_rows:main', 'preset_search = washout_tuner.preset_search:main', 'return_margin = washout_tuner.return_margin:main']},
)
