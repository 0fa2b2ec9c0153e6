from setuptools import find_packages, setup

package_name = 'strip_opcua'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['nodeset/*.xml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/nodeset',
         ['strip_opcua/nodeset/StripStabilizer.NodeSet2.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='Strip stabilizer developers',
    maintainer_email='dev@strip-stabilizer.invalid',
    description='OPC UA server of the strip stabilizer for plant HMIs and the line PLC.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'strip_opcua = strip_opcua.node:main',
            'strip-opcua-user = strip_opcua.users:main',
        ],
    },
)
