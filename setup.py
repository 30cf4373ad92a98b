"""ament_python package: `colcon build` in a Jazzy workspace, or `pip install .`."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "bearing_sim_ros"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["tests", "tests.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/config/monitor", glob("config/monitor/*.yaml")),
        (f"share/{PACKAGE}/launch", glob("launch/*.launch.py")),
        (f"share/{PACKAGE}/foxglove", glob("foxglove/*.json")),
    ],
    python_requires=">=3.10",
    # Versions are pinned in requirements.txt (the one place); these are the names.
    install_requires=["numpy", "scipy", "numba", "llvmlite", "pyyaml", "tqdm"],
    extras_require={"recorder": ["mcap", "zstandard", "lz4"], "figures": ["matplotlib"],
                    "export": ["pyarrow", "soundfile", "h5py"],
                    "dataset": ["dask", "distributed", "pyarrow"], "live": ["foxglove-sdk"],
                    "benchmark": ["scikit-learn"],
                    "test": ["pytest"]},
    zip_safe=True,
    maintainer="bearing_sim_ros developers",
    maintainer_email="bearing-sim@example.com",
    description="Virtual accelerometer for a ball bearing: outer-race, inner-race and ball defects",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "bearing-sim = bearing_sim_ros.cli:main",
            "bearing_sim_node = bearing_sim_ros.ros.node:main",
            "bearing_sim_recorder = bearing_sim_ros.ros.recorder_node:main",
            "bearing_monitor = bearing_sim_ros.ros.monitor_node:main",
            "bearing_fleet_node = bearing_sim_ros.ros.fleet_node:main",
        ],
    },
)
