"""Build description of the motion_common ament_python package."""

from setuptools import find_packages, setup

PACKAGE = 'motion_common'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Motion cueing maintainers',
    maintainer_email='maintainers@motion-cueing.org',
    description='The ground floor of the motion cueing packages: frames, constants, LTI discretisation and the ROS glue (executor, node runner, message helpers).',
    license='Apache-2.0',
    entry_points={'console_scripts': []},
)
