from setuptools import find_packages, setup

package_name = 'strip_line'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['config/*.yaml', 'scenarios/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['strip_line/config/line.yaml']),
        ('share/' + package_name + '/scenarios', ['strip_line/scenarios/default.yaml']),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='Strip stabilizer developers',
    maintainer_email='dev@strip-stabilizer.invalid',
    description='Launcher of the strip stabilizer line: process manager, scenario node, '
                'live status.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'strip-line = strip_line.cli:main',
            'strip_scenario = strip_line.scenario_node:main',
            'strip_status = strip_line.status_node:main',
        ],
    },
)
