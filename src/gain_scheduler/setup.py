from setuptools import find_packages, setup

package_name = 'gain_scheduler'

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
    description='Online PPF gain scheduler and instability guard of the strip stabilizer.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'gain_scheduler = gain_scheduler.node:main',
        ],
    },
)
