"""The package's top level: every layer's __all__ is re-exported, with no name shadowed."""
import cgakin
from cgakin import geometry, ik, kinematics, vision

ALGEBRA = ["Multivector", "up", "down", "exp", "log_motor", "apply", "allclose", "e0", "e1", "e2", "e3",
           "ep", "em", "einf", "E", "I", "scalar", "blade_name", "blade_index"]


def test_layers_reexported_without_collisions():
    seen = {name: "algebra" for name in ALGEBRA}
    for mod in (geometry, kinematics, vision, ik):
        for name in mod.__all__:
            assert name not in seen, f"{mod.__name__}.{name} collides with {seen[name]}.{name}"
            seen[name] = mod.__name__
            assert getattr(cgakin, name) is getattr(mod, name), name
    for name in ALGEBRA:
        assert hasattr(cgakin, name), name
