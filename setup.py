"""ament_python package ambush_planner: the pure core and its ROS 2 node."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'ambush_planner'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(include=[PACKAGE, f'{PACKAGE}.*']),
    package_data={PACKAGE: ['data/*', 'py.typed']},
    data_files=[
        ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
        (f'share/{PACKAGE}', ['package.xml']),
        (f'share/{PACKAGE}/data', glob(f'{PACKAGE}/data/*')),
        (f'share/{PACKAGE}/config', glob('config/*.yaml')),
        (f'share/{PACKAGE}/sros2', glob('resource/sros2/*.xml')),
        (f'share/{PACKAGE}', ['resource/rosdep.yaml']),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='ambush_planner developers',
    maintainer_email='dev@ambush-planner.invalid',
    description='Adversary-aware route planning with ambush games (Boidot, Marzuoli, Feron).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            f'ambush_planner_node = {PACKAGE}.ros.start:main',
            f'ambush-planner = {PACKAGE}.cli:main',
        ],
    },
)
