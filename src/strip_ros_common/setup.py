from setuptools import find_packages, setup

package_name = 'strip_ros_common'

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
    description='Topic names, QoS profiles, parameter helpers, node entry point (strip graph).',
    license='Apache-2.0',
)
