import subprocess
import sys

import hybridsa


def test_public_names_resolve():
    for name in hybridsa.__all__:
        assert getattr(hybridsa, name) is not None, name


def test_top_level_import_does_not_pull_torch():
    code = "import sys, hybridsa; print('torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
