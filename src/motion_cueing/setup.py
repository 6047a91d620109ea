"""Build description of the motion_cueing ament_python package."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'motion_cueing'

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
    description='Classical washout motion cueing (tanh scaling, tilt coordination, translational and angular washout) after Thondel.',
    license='Apache-2.0',
    entry_points={'console_scripts': [
        'washout = motion_cueing.washout_node:main',
        'mpc_cueing = motion_cueing.mpc_node:main',
        'vehicle_input = motion_cueing.vehicle_input_node:main',
        'cueing_pipeline = motion_cueing.pipeline_node:main',
        'step_response = motion_cueing.step_response:main']},
)
