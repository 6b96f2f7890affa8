from glob import glob

from setuptools import find_packages, setup

package_name = 'pose_tools'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    package_data={package_name: ['presets/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml') + glob('config/*.xml')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.*')),
        ('share/' + package_name + '/rviz', glob('rviz/*.rviz')),
    ],
    # numpy 1.26.4 (Ubuntu 24.04's, make test-core-ubuntu) to 2.x (.venv) run test/core.
    install_requires=['setuptools', 'numpy>=1.26.4,<3'],
    zip_safe=True,
    maintainer='pose_tools maintainers',
    maintainer_email='pose-tools@example.org',
    description='Pose mathematics for ROS 2: rotations, transforms, DH kinematics, cameras.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'camera_projector = pose_tools.nodes.camera_projector:main',
            'dh_pose_publisher = pose_tools.nodes.dh_pose_publisher:main',
            'pose_tools_suite = pose_tools.nodes.suite:main',
            'rotation_converter = pose_tools.nodes.rotation_converter:main',
        ],
    },
)
