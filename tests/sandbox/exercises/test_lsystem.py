"""The L-system checkers accept correct answers and explain wrong ones."""

import math

from sandbox.exercises.lsystem import check_rewrite, check_turtle_end


def parallel(string, rules):
    return "".join(rules.get(ch, ch) for ch in string)


def sequential(string, rules):
    for sym, succ in rules.items():
        string = string.replace(sym, succ)
    return string


def test_rewrite_passes_and_sequential_replacement_gets_the_hint():
    assert check_rewrite(parallel).passed
    result = check_rewrite(sequential)
    assert not result.passed and "at the same time" in result.message and "'A'" in result.message
    assert "ZeroDivisionError" in check_rewrite(lambda s, r: 1 / 0).message


def turtle_end(string, angle):
    x = y = 0.0
    heading = math.pi / 2
    stack = []
    for ch in string:
        if ch == "F":
            x, y = x + math.cos(heading), y + math.sin(heading)
        elif ch in "+-":
            heading += math.radians(angle) * (1 if ch == "+" else -1)
        elif ch == "[":
            stack.append((x, y, heading))
        elif ch == "]":
            x, y, heading = stack.pop()
    return x, y


def test_turtle_end_passes_and_reversed_turns_get_the_hint():
    assert check_turtle_end(turtle_end).passed
    flipped = lambda s, a: turtle_end(s, -a)  # noqa: E731
    result = check_turtle_end(flipped)
    assert not result.passed and "wrong way" in result.message
    no_pop = lambda s, a: turtle_end(s.replace("[", "").replace("]", ""), a)  # noqa: E731
    assert not check_turtle_end(no_pop).passed
    assert "(x, y)" in check_turtle_end(lambda s, a: "here").message
