"""The ids in gymnasium's registry, when gymnasium is importable."""


def register_envs():
    """Registers strider/BipedalWalker-v3 and strider/BipedalWalkerHardcore-v3
    (and their vector entry points); True if gymnasium was there to take them."""
    try:
        import gymnasium
    except ImportError:
        return False
    for env_id, hardcore in (("strider/BipedalWalker-v3", False),
                             ("strider/BipedalWalkerHardcore-v3", True)):
        if env_id in gymnasium.registry:
            continue
        kwargs = dict(id=env_id, entry_point="strider.env:BipedalWalker",
                      kwargs={"hardcore": hardcore})
        try:
            gymnasium.register(vector_entry_point="strider.vector:VectorEnv", **kwargs)
        except TypeError:  # gymnasium < 1.0 has no vector entry points
            gymnasium.register(**kwargs)
    return True
