"""iaofc.gym: the navigation simulator as Gymnasium environments (docs/gym.md). Needs the
``gym`` extra (``pip install iaofc[gym]``).

:class:`NavigationEnv` (a ``gymnasium.Env``) and :class:`NavigationVectorEnv` (a
``gymnasium.vector.VectorEnv`` whose step advances all robots in one native call). Importing
this module registers ``iaofc/Navigation-v0`` (``gymnasium.make``, and ``gymnasium.make_vec``
with ``vectorization_mode="vector_entry_point"``), ``iaofc/BARN-v0`` and ``iaofc/DynaBARN-v0``.
"""
try:
    import gymnasium as _gymnasium
except ImportError as e:  # pragma: no cover - the extra is installed for the tests
    raise ImportError("iaofc.gym needs gymnasium: pip install 'iaofc[gym]'") from e

from .envs import GUIDANCES, ROBOTS, SENSORS, NavigationEnv, NavigationVectorEnv

__all__ = ["NavigationEnv", "NavigationVectorEnv", "SENSORS", "GUIDANCES", "ROBOTS"]


def _register() -> None:
    ids = {"iaofc/Navigation-v0": ("iaofc.gym.envs:NavigationEnv", "iaofc.gym.envs:NavigationVectorEnv"),
           "iaofc/BARN-v0": ("iaofc.gym.envs:make_barn_env", "iaofc.gym.envs:make_barn_vector_env"),
           "iaofc/DynaBARN-v0": ("iaofc.gym.envs:make_dynabarn_env", "iaofc.gym.envs:make_dynabarn_vector_env")}
    for env_id, (entry, vector_entry) in ids.items():
        if env_id not in _gymnasium.registry:
            _gymnasium.register(id=env_id, entry_point=entry, vector_entry_point=vector_entry)


_register()
