"""Launch the virtual accelerometer the ROS way: the bearing_sim node, the recorder and the
reference monitor.

    ros2 launch bearing_sim_ros bearing_sim.launch.py
    ros2 launch bearing_sim_ros bearing_sim.launch.py params_file:=/path/scenario.yaml \\
        daq_rate:=2000000.0 record:=false

Arguments: params_file (default the installed config/default.yaml), daq_rate (Hz; empty: the
file's), record (true/false), bag (the recorder's output directory; empty: bags/<scenario>_
<time>), monitor (true/false). Needs launch and launch_ros (a ROS 2 Jazzy installation);
tests/test_launch.py checks what can be checked without them.
"""

from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

from launch import LaunchDescription

PACKAGE = "bearing_sim_ros"


def generate_launch_description():
    params_file = LaunchConfiguration("params_file")
    daq_rate = LaunchConfiguration("daq_rate")
    record = LaunchConfiguration("record")
    bag = LaunchConfiguration("bag")
    monitor = LaunchConfiguration("monitor")
    return LaunchDescription([
        DeclareLaunchArgument(
            "params_file", description="ROS parameter file of the scenario",
            default_value=PathJoinSubstitution([FindPackageShare(PACKAGE), "config",
                                                "default.yaml"])),
        DeclareLaunchArgument("daq_rate", default_value="51200.0",
                              description="DAQ sample rate, Hz (640 to 2e6)"),
        DeclareLaunchArgument("record", default_value="true",
                              description="record the stream into an MCAP bag"),
        DeclareLaunchArgument("bag", default_value="",
                              description="bag directory (empty: bags/<scenario>_<time>)"),
        DeclareLaunchArgument("monitor", default_value="true",
                              description="run the reference condition monitor"),
        Node(package=PACKAGE, executable="bearing_sim_node", name="bearing_sim",
             output="screen",
             parameters=[params_file, {"daq_rate": ParameterValue(daq_rate, value_type=float)}]),
        Node(package=PACKAGE, executable="bearing_sim_recorder", name="bearing_sim_recorder",
             output="screen", condition=IfCondition(record), parameters=[{"out": bag}]),
        Node(package=PACKAGE, executable="bearing_monitor", name="bearing_monitor",
             output="screen", condition=IfCondition(monitor)),
    ])
