from setuptools import find_packages, setup

package_name = 'strip_model'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    package_data={'strip_model': ['data/*.json']},
    zip_safe=True,
    maintainer='Strip stabilizer developers',
    maintainer_email='dev@strip-stabilizer.invalid',
    description='ROS-free core of the strip stabilizer (FE model, Krylov reduction, PPF limits).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'strip-model = strip_model.cli:main',
            'strip-analyze = strip_model.paper.cli:main',
        ],
    },
)
