"""Progress reports: plain throttled lines in a log, one redrawn bar on a terminal."""

import io

from pipelines.progress import Progress


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_a_log_gets_the_first_the_last_and_at_most_one_line_a_second():
    out = io.StringIO()
    with Progress("steps", stream=out, interval=3600.0) as bar:
        for k in range(1, 101):
            bar.update(k, 100, f"x {k}")
    lines = out.getvalue().splitlines()
    assert [ln.split(" ")[0] for ln in lines] == ["[1/100]", "[100/100]"]
    assert lines[0].startswith("[1/100] steps: x 1 (") and "left)" in lines[0]
    assert "in all)" in lines[1]


def test_a_terminal_gets_one_bar_redrawn_in_place_ending_with_a_newline():
    out = _Tty()
    with Progress("steps", stream=out, interval=0.0, width=10) as bar:
        for k in range(1, 5):
            bar.update(k, 4)
    text = out.getvalue()
    assert text.count("\r") == 4 and text.endswith("\n") and text.count("\n") == 1
    assert "##########" in text.split("\r")[-1] and "[4/4] steps" in text


def test_the_warm_up_refuses_an_unknown_group(capsys):
    from pipelines.warmup import GROUPS, main

    assert main(["nope"]) == 2 and "valid: " + ", ".join(GROUPS) in capsys.readouterr().err
