"""strider's ids in Gymnasium's registry, without importing strider.

    strider/BipedalWalker-v3          entry point strider.env:BipedalWalker
    strider/BipedalWalkerHardcore-v3  (vector entry point strider.vector:VectorEnv)

The entry points are strings, so registering imports only gymnasium; strider
itself is imported by the first gymnasium.make of one of its ids.

Three ways in (docs/python.md):
- `import strider` registers them (strider.registration);
- an installed strider declares the `gymnasium.envs` entry point
  `strider = strider_gymnasium:register_envs`, which gym and Gymnasium 0.26 to
  0.29 load when they are imported;
- Gymnasium 1.x loads no such entry points, so an install also puts
  `strider_gymnasium.pth` in site-packages: it calls install(), which
  registers the ids as soon as a process imports gymnasium.
This module uses nothing but the standard library until gymnasium is there.
"""

import importlib.util
import sys
import warnings

# id -> (hardcore, max_episode_steps), as Gymnasium registers its own walkers
# (reward_threshold 300).
IDS = {
    "strider/BipedalWalker-v3": (False, 1600),
    "strider/BipedalWalkerHardcore-v3": (True, 2000),
}
REWARD_THRESHOLD = 300


def register_envs(gymnasium=None):
    """Registers the ids that are not registered yet; True if gymnasium was
    importable to take them."""
    if gymnasium is None:
        try:
            import gymnasium
        except ImportError:
            return False
    for env_id, (hardcore, max_steps) in IDS.items():
        if env_id in gymnasium.registry:
            continue
        kwargs = dict(id=env_id, entry_point="strider.env:BipedalWalker",
                      kwargs={"hardcore": hardcore}, max_episode_steps=max_steps,
                      reward_threshold=REWARD_THRESHOLD)
        try:
            gymnasium.register(vector_entry_point="strider.vector:VectorEnv", **kwargs)
        except TypeError:  # gymnasium < 1.0 has no vector entry points
            gymnasium.register(**kwargs)
    return True


class _RegisterOnImport:
    """A meta-path finder that lets `import gymnasium` run as usual, then
    registers the ids; it removes itself at that import."""

    def find_spec(self, name, path=None, target=None):
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        exec_module = spec.loader.exec_module

        def exec_then_register(module):
            exec_module(module)
            _register_quietly(module)

        spec.loader.exec_module = exec_then_register
        return spec


def _register_quietly(gymnasium):
    """register_envs, turning a failure into a warning: a strider problem must
    not break `import gymnasium`."""
    try:
        register_envs(gymnasium)
    except Exception as e:  # pragma: no cover - a broken install
        warnings.warn(f"strider could not register its ids with gymnasium: {e}")


def install():
    """Registers the ids now if gymnasium is imported, else when it is (the
    .pth file's call)."""
    if "gymnasium" in sys.modules:
        _register_quietly(sys.modules["gymnasium"])
    elif not any(isinstance(f, _RegisterOnImport) for f in sys.meta_path):
        sys.meta_path.insert(0, _RegisterOnImport())
