"""The launch file, checked without launch_ros (not installable here): it parses, and every
executable, package path and parameter file it names exists in a real install of the
package (`setup.py install` into a temporary prefix, as colcon's ament_python build does,
with the ament layout of setup.cfg)."""

import ast
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LAUNCH = ROOT / "launch" / "bearing_sim.launch.py"


def _calls(tree, name):
    return [n for n in ast.walk(tree) if isinstance(n, ast.Call)
            and getattr(n.func, "id", getattr(n.func, "attr", "")) == name]


def _keyword(call, key):
    for k in call.keywords:
        if k.arg == key and isinstance(k.value, ast.Constant):
            return k.value.value
    return None


def test_launch_file_names_only_what_the_install_has(tmp_path):
    tree = ast.parse(LAUNCH.read_text())
    assert any(isinstance(n, ast.FunctionDef) and n.name == "generate_launch_description"
               for n in tree.body)
    executables = {_keyword(c, "executable") for c in _calls(tree, "Node")}
    assert executables == {"bearing_sim_node", "bearing_sim_recorder", "bearing_monitor"}
    args = {c.args[0].value for c in _calls(tree, "DeclareLaunchArgument")}
    assert args == {"params_file", "daq_rate", "record", "bag", "monitor"}
    share_paths = [[e.value for e in c.args[0].elts[1:]]
                   for c in _calls(tree, "PathJoinSubstitution")]
    src, prefix = tmp_path / "src", tmp_path / "install"
    src.mkdir()
    for name in ("setup.py", "setup.cfg", "package.xml", "resource", "config", "launch",
                 "bearing_sim_ros"):
        (shutil.copytree if (ROOT / name).is_dir() else shutil.copy)(
            ROOT / name, src / name, **({"ignore": shutil.ignore_patterns("__pycache__")}
                                        if (ROOT / name).is_dir() else {}))
    subprocess.run([sys.executable, "setup.py", "-q", "install", "--prefix", str(prefix),
                    "--single-version-externally-managed", "--record", str(tmp_path / "r.txt")],
                   cwd=src, check=True, capture_output=True, timeout=300)
    share = prefix / "share" / "bearing_sim_ros"
    assert (share / "launch" / LAUNCH.name).is_file()
    assert (share / "package.xml").is_file()
    assert (prefix / "share/ament_index/resource_index/packages/bearing_sim_ros").is_file()
    for parts in share_paths:
        assert (share.joinpath(*parts)).is_file(), parts
    for exe in executables:  # where `ros2 run` looks (setup.cfg install_scripts)
        assert (prefix / "lib" / "bearing_sim_ros" / exe).is_file(), exe
