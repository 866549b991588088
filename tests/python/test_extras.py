"""`pip install .` gives the planner with numpy alone: nothing optional is imported until used."""

import subprocess
import sys
import textwrap

OPTIONAL = ("matplotlib", "dask", "distributed", "pyarrow", "tqdm", "scipy", "mujoco", "toppra", "viser",
            "example_robot_data", "pinocchio")

BLOCKER = textwrap.dedent(f"""
    import sys

    class Blocked:
        # Stands for an environment without the extras: importing any of them fails.
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in {OPTIONAL!r}:
                raise ImportError(f"No module named {{name!r}} (blocked)", name=name)
            return None

    sys.meta_path.insert(0, Blocked())
""")


def run(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", BLOCKER + textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=300)


def test_planning_needs_only_numpy():
    done = run("""
        import zpm

        scene = zpm.scenarios.emplacement(1)
        result = zpm.plan(scene, seed=0, time_limit=10.0)
        assert result.solved and result.exact, result.message
        assert abs(result.base_displacement).max() < 1e-7
        connection = zpm.connect_on_zpm(scene.model, scene.goal, scene.goal + 0.05)
        print(sorted(m for m in sys.modules if m.split(".")[0] in {OPTIONAL!r}))
    """.replace("{OPTIONAL!r}", repr(OPTIONAL)))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


def test_blocker_blocks():
    # Guards the test above: were the blocker inert, it would pass on any install.
    done = run("import matplotlib")
    assert done.returncode != 0 and "blocked" in done.stderr


def test_command_line_names_the_missing_extra():
    done = run("import zpm.tools.cli")
    assert done.returncode != 0
    assert "[experiments] extra" in done.stderr and "not installed" in done.stderr


def test_optional_features_name_their_extra():
    done = run("""
        import numpy as np
        import zpm

        scene = zpm.scenarios.random_scene(7, 0, seed=0, model="free-floating")
        path = np.array([scene.goal, scene.goal + 0.01])
        rest = np.zeros((2, scene.model.n_joints))
        names = [f"joint_{i}" for i in range(len(scene.goal))]
        still = zpm.Trajectory(np.array([0.0, 1e-3]), np.vstack([scene.goal] * 2), rest, rest, names)
        calls = [lambda: zpm.render(scene, path, "scene.png"), lambda: zpm.time_parametrize(path, 1.0, 1.0),
                 lambda: zpm.simulate(scene, still, zpm.PDServo()), lambda: zpm.view(scene, path), lambda: zpm.sweep("x.csv")]
        for call in calls:
            try:
                call()
            except ImportError as error:
                print(error)
    """)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    for extra in ("[viz]", "[trajectory]", "[sim]", "[viewer]", "[experiments]"):
        assert any(extra in line for line in lines), (extra, lines)
