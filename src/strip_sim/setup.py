from setuptools import find_packages, setup

package_name = 'strip_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Strip stabilizer developers',
    maintainer_email='dev@strip-stabilizer.invalid',
    description='Plant simulator of the strip stabilizer: reduced strip, actuators, sensors, '
                'disturbances, real-time and lockstep clocks.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'strip_sim = strip_sim.node:main',
        ],
    },
)
