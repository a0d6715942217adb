"""The committed generated kernels are exactly what cpp/codegen/gen_kernels.py writes (Sophus habit)."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "cpp/include/cgakin/algebra/generated"


def test_generated_kernels_are_up_to_date(tmp_path):
    subprocess.run([sys.executable, str(ROOT / "cpp/codegen/gen_kernels.py"), str(tmp_path)], check=True)
    produced = sorted(p.name for p in tmp_path.iterdir())
    assert produced == sorted(p.name for p in GENERATED.iterdir())
    for name in produced:
        assert (tmp_path / name).read_text() == (GENERATED / name).read_text(), (
            f"{name} is stale: run python3 cpp/codegen/gen_kernels.py"
        )


def test_generator_sign_table_matches_the_metric():
    """Independent check of the generator's blade arithmetic: e_i e_i = metric, e_i e_j = -e_j e_i."""
    sys.path.insert(0, str(ROOT / "cpp/codegen"))
    import gen_kernels as g

    for i, m in enumerate([1, 1, 1, 1, -1]):
        assert g.blade_gp(1 << i, 1 << i) == (m, 0)
        for j in range(5):
            if i != j:
                s1, k1 = g.blade_gp(1 << i, 1 << j)
                s2, k2 = g.blade_gp(1 << j, 1 << i)
                assert k1 == k2 == (1 << i) | (1 << j) and s1 == -s2
