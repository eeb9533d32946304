"""Stage outputs are written whole or not at all."""

import pytest

from pipelines.paths import replacing


def test_replacing_keeps_the_old_file_when_writing_fails(tmp_path):
    out = tmp_path / "sub" / "table.csv"
    with replacing(out) as tmp:
        tmp.write_text("first\n")
    assert out.read_text() == "first\n"
    with pytest.raises(RuntimeError):
        with replacing(out) as tmp:
            tmp.write_text("half")
            raise RuntimeError("interrupted")
    assert out.read_text() == "first\n"
    assert sorted(p.name for p in out.parent.iterdir()) == ["table.csv"]
