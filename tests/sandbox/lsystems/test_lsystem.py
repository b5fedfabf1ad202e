"""Tests for sandbox.lsystems.lsystem: classic string lengths, stochastic, context-sensitive
and parametric systems, stages, a slow rewriting oracle, limits, and bad input. (The
notation is tested in test_notation.py, the gallery in test_examples.py.)"""

import math
import re
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from memory_use import refusal_peak

import sandbox.lsystems.lsystem as lsystem_module
from sandbox.lsystems import CHAPTER_CHOICES, example, LSystem, parse_productions, parse_stages
from sandbox.lsystems.lsystem import MAX_LENGTH


# -- slow obvious oracles ---------------------------------------------------------------------------
def oracle_rewrite(string, rules, choices=None):
    """Context-free rewriting, one symbol at a time: rules {symbol: [successors]}."""
    out, used = [], 0
    for ch in string:
        options = rules.get(ch)
        if options is None:
            out.append(ch)
        elif len(options) == 1:
            out.append(options[0])
        else:
            out.append(options[choices[used]])
            used += 1
    assert choices is None or used == len(choices)
    return "".join(out)


def oracle_left(string, i, ignore):
    """The left context of position i, found by walking left: skip ignored symbols, jump
    over complete [...] branches, step out of the branch that contains i."""
    j, depth = i - 1, 0
    while j >= 0:
        ch = string[j]
        if ch == "]":
            depth += 1
        elif ch == "[":
            depth = max(depth - 1, 0)
        elif depth == 0 and ch not in ignore:
            return ch
        j -= 1
    return None


def oracle_right(string, i, ignore):
    j, depth = i + 1, 0
    while j < len(string):
        ch = string[j]
        if ch == "[":
            depth += 1
        elif ch == "]":
            if depth == 0:
                return None  # the branch ends
            depth -= 1
        elif depth == 0 and ch not in ignore:
            return ch
        j += 1
    return None


# -- (a) reference values ------------------------------------------------------------------------


def test_algae_grows_in_fibonacci_lengths():
    lengths = [len(s) for s in example("algae").derivation(20)]
    fib = [1, 2]
    while len(fib) < 21:
        fib.append(fib[-1] + fib[-2])
    assert lengths == fib
    assert example("algae").derivation(4) == ["A", "AB", "ABA", "ABAAB", "ABAABABA"]


def test_quadratic_koch_island_string_lengths():
    """F+F+F+F with F -> F+F-F-FF+F+F-F: F_n = 4 * 8^n and each F adds 6 turns, so
    L_n = 4 * 8^n + 3 + 24 (8^n - 1) / 7."""
    island = example("quadratic Koch island")
    for n, s in enumerate(island.derivation(5)):
        assert s.count("F") == 4 * 8**n
        assert len(s) == 4 * 8**n + 3 + 24 * (8**n - 1) // 7


def test_abop_parametric_derivation():
    steps = example("parametric").derivation(5)
    assert steps == ["B(2)A(4,4)", "B(1)B(4)A(1,0)", "B(0)B(3)A(2,1)", "CB(2)A(4,3)", "CB(1)A(8,7)",
                     "CB(0)B(8)A(1.14285714286,0)"]


def test_context_sensitive_signal_travels_along_branches():
    signal = example("signal")
    assert signal.derivation(4) == ["b[a]a[a]aaa", "a[b]b[a]aaa", "a[a]a[b]baa", "a[a]a[a]aba",
                                    "a[a]a[a]aab"]
    flat = LSystem("baaaa", ["b < a -> b", "b -> a"])
    assert flat.derive(3) == "aaaba"
    # ignored symbols are skipped when matching the context
    turned = LSystem("b+-a", ["b < a -> b", "b -> a"], ignore="+-")
    assert turned.derive(1) == "a+-b"
    assert LSystem("b+-a", ["b < a -> b", "b -> a"]).derive(1) == "a+-a"


def test_right_context_and_precedence_over_context_free():
    ls = LSystem("aab", ["a > b -> X", "a -> Y"])
    assert ls.derive(1) == "YXb"
    two = LSystem("xyaz", ["x y < a > z -> Q"])
    assert two.derive(1) == "xyQz"
    assert LSystem("yxaz", ["x y < a > z -> Q"]).derive(1) == "yxaz"


# -- stochastic ---------------------------------------------------------------------------------
def test_stochastic_derivations_repeat_with_the_same_seed():
    plant = example("stochastic plant")
    a = plant.derive(4, rng=np.random.default_rng(12))
    b = plant.derive(4, rng=np.random.default_rng(12))
    c = plant.derive(4, rng=np.random.default_rng(13))
    assert a == b and a != c


def test_stochastic_choices_follow_the_probabilities():
    ls = LSystem("F" * 20000, ["F -> a : 0.2", "F -> b : 0.5", "F -> c : 0.3"])
    s = ls.derive(1, rng=np.random.default_rng(0))
    for symbol, p in (("a", 0.2), ("b", 0.5), ("c", 0.3)):
        sigma = math.sqrt(p * (1 - p) / 20000)
        assert abs(s.count(symbol) / 20000 - p) < 4 * sigma, symbol
    # and over many seeds, one occurrence at a time
    one = LSystem("F", ["F -> a : 0.25", "F -> b : 0.75"])
    hits = sum(one.derive(1, rng=np.random.default_rng(seed)) == "a" for seed in range(2000))
    assert abs(hits / 2000 - 0.25) < 4 * math.sqrt(0.25 * 0.75 / 2000)
    # alternatives without probabilities are equally likely
    even = LSystem("F" * 9000, {"F": ["a", "b", "c"]}).derive(1, rng=np.random.default_rng(1))
    assert all(abs(even.count(x) / 9000 - 1 / 3) < 4 * math.sqrt(2 / 9 / 9000) for x in "abc")


def test_stochastic_contextual_path_follows_probabilities_too():
    ls = LSystem("x" + "F" * 6000, ["x < F -> a : 0.5", "x < F -> b : 0.5", "F -> F"])
    s = ls.derive(1, rng=np.random.default_rng(3))
    assert s[1] in "ab" and s[2:] == "F" * 5999  # only the F right after x has the context


# -- (b) properties against the oracle ---------------------------------------------------------------
def test_fast_rewriting_matches_the_oracle_on_random_grammars():
    rng = np.random.default_rng(5)
    alphabet = "ABF+-[]"
    for case in range(40):
        rules = {}
        for sym in "ABF":
            if rng.random() < 0.8:
                count = 1 if case % 2 == 0 else int(rng.integers(1, 4))
                rules[sym] = ["".join(rng.choice(list(alphabet), int(rng.integers(0, 6)))) for _ in range(count)]
        ls = LSystem("AB", rules)
        s = "AB"
        for step in range(4):
            multi = sum(len(rules.get(ch, ())) > 1 for ch in s)
            choices = rng.integers(0, 3, multi).tolist()
            choices = [min(c, len(rules[ch]) - 1) for c, ch in
                       zip(choices, [ch for ch in s if len(rules.get(ch, ())) > 1])]
            expected = oracle_rewrite(s, rules, choices)
            assert ls.rewrite(s, choices=choices) == expected
            s = expected
            if len(s) > 5000:
                break


def test_context_matching_matches_the_oracle():
    rng = np.random.default_rng(6)
    ignore = "+-"
    for case in range(60):
        body = "".join(rng.choice(list("ab+-"), int(rng.integers(1, 25))))
        # sprinkle balanced brackets
        s = ""
        for ch in body:
            s += ch
            if rng.random() < 0.15:
                s += "[" + "".join(rng.choice(list("ab+"), int(rng.integers(0, 4)))) + "]"
        ls = LSystem(s, ["a < b > a -> X", "b < b -> Y", "b > b -> Z"], ignore=ignore)
        got = ls.derive(1)
        expected = []
        for i, ch in enumerate(s):
            left, right = oracle_left(s, i, ignore), oracle_right(s, i, ignore)
            if ch == "b" and left == "a" and right == "a":
                expected.append("X")
            elif ch == "b" and left == "b":
                expected.append("Y")
            elif ch == "b" and right == "b":
                expected.append("Z")
            else:
                expected.append(ch)
        assert got == "".join(expected), (s, got)


@given(axiom=st.text("AB+", min_size=1, max_size=6),
       succ_a=st.text("AB+[]", max_size=5), succ_b=st.text("AB-", max_size=5),
       n=st.integers(0, 5))
def test_derivation_steps_are_repeated_rewrites(axiom, succ_a, succ_b, n):
    ls = LSystem(axiom, {"A": succ_a, "B": succ_b})
    steps = ls.derivation(n)
    assert len(steps) == n + 1 and steps[0] == axiom
    for k in range(n):
        assert ls.rewrite(steps[k]) == steps[k + 1] == oracle_rewrite(steps[k], {"A": [succ_a], "B": [succ_b]})
    assert ls.derive(n) == steps[-1]


def test_general_path_agrees_with_the_fast_path():
    """A condition that always holds sends the same grammar through the module-by-module
    path: it must give the same strings as the translate/numpy path."""
    fast = LSystem("X", {"X": "F-[[X]+X]+F[+FX]-X", "F": "FF"})
    slow = LSystem("X", ["X : 1 > 0 -> F-[[X]+X]+F[+FX]-X", "F : 1 > 0 -> FF"])
    assert fast.derivation(4) == slow.derivation(4)
    st_fast = LSystem("F", {"F": ["F[+F]", "F[-F]F"]})
    st_slow = LSystem("F", ["F : 1 > 0 -> F[+F]", "F : 1 > 0 -> F[-F]F"])
    s = "F"
    for step in range(4):
        picks = [(i * 7 + step) % 2 for i in range(s.count("F"))]
        a, b = st_fast.rewrite(s, choices=picks), st_slow.rewrite(s, choices=picks)
        assert a == b
        s = a


# -- ages, parametric, terminals --------------------------------------------------------------------
def test_productions_that_change_with_age():
    ls = LSystem("A", {"A": "BA"}, stages={2: {"A": "CA"}, 4: {"A": "A"}})
    assert ls.derivation(5) == ["A", "BA", "BBA", "BBCA", "BBCCA", "BBCCA"]
    assert [p.text for p in ls.productions_at(3)] == ["A -> CA"]
    young_old = example("young and old")
    before = young_old.derive(3)
    assert "@" not in before and young_old.derive(4).count("@") > 0


def test_parametric_conditions_expressions_and_contexts():
    ls = LSystem("A(3)", ["A(n) : n > 0 -> F(n*2)A(n-1)", "A(n) : n <= 0 -> @"])
    assert ls.derive(4) == "F(6)F(4)F(2)@"
    ctx = LSystem("B(2)A(1)", ["B(x) < A(y) : x + y > 2 -> A(x*y)"])
    assert ctx.derive(1) == "B(2)A(2)"
    assert LSystem("B(1)A(1)", ["B(x) < A(y) : x + y > 2 -> A(x*y)"]).derive(1) == "B(1)A(1)"
    funcs = LSystem("A(4)", ["A(x) -> A(sqrt(x) + max(1, x) * pi)"]).derive(1)
    assert funcs == f"A({2 + 4 * math.pi:.12g})"
    tree = example("parametric tree")
    steps = tree.derivation()  # until no A is left: the twigs ended in leaves
    assert len(steps) == 9 and tree.is_terminal(steps[-1]) and not tree.is_terminal(steps[-2])
    assert "A(" not in steps[-1] and "@(0.25)" in steps[-1]


def test_derivation_until_terminal_and_never_ending():
    assert LSystem("S", ["S -> aB", "B -> b"]).derivation() == ["S", "aB", "ab"]
    with pytest.raises(ValueError, match="still non-terminal symbols after 7 steps"):
        LSystem("F", {"F": "F+F"}).derivation(max_steps=7)


def test_reading_productions_in_every_form():
    forms = [
        {"A": "AB", "B": "A"},
        ["A -> AB", "B -> A"],
        "# algae\nA -> AB\n\nB -> A\n",
        [{"A": "AB"}, "B->A"],
    ]
    for form in forms:
        assert LSystem("A", form).derive(5) == "ABAABABAABAAB"
    weighted = parse_productions({"F": [("F[+F]", 0.5), ("F[-F]", 0.5)]})
    assert [p.probability for p in weighted] == [0.5, 0.5]
    single = parse_productions({"F": ("FF", 1.0)})
    assert single[0].successor == (("F", ()), ("F", ()))


# -- bad input and guards ---------------------------------------------------------------------------
@pytest.mark.parametrize("productions, words", [
    (["F -> a : 0.5", "F -> b : 0.4"], ["must sum to 1", "0.5 + 0.4 = 0.9"]),
    (["F -> a : 0.5", "F -> b"], ["all carry a probability or none"]),
    (["F -> a : 1.5"], ["(0, 1]", "1.5"]),
    (["F -> a : lots"], ["probability after ':' must be a number", "'lots'"]),
    (["F = FF"], ["exactly one '->'"]),
    (["AB -> A"], ["predecessor must be one symbol", "2 symbols"]),
    (["-> A"], ["predecessor must be one symbol", "nothing"]),
    (["A(x) -> B(y)"], ["'y' is not a parameter", "parameters: x"]),
    (["A(x) -> B(x*)"], ["cannot read the expression 'x*'"]),
    (["A(x) -> B(__import__('os'))"], ["unknown function"]),
    (["A(x) -> B(x.real)"], ["Attribute is not allowed"]),
    (["A(x, x) -> B"], ["used twice"]),
    (["A(2) -> B"], ["formal parameter must be a name"]),
    (["A -> B(1"], ["never closed"]),
    (["a < b < c -> d"], ["left < predecessor > right"]),
    ({"A": 5}, ["successor string"]),
    (42, ["must be a dict"]),
])
def test_malformed_productions_say_what_is_wrong(productions, words):
    with pytest.raises(ValueError) as info:
        LSystem("A", productions)
    for w in words:
        assert w in str(info.value), str(info.value)


def test_size_limit_gives_the_length_it_would_reach():
    ls = LSystem("F", {"F": "FF"})
    with pytest.raises(ValueError, match=r"step 10 would make a string of 1,024 symbols, more than "
                                         r"max_length = 1,000; .*max_length=1024"):
        ls.derive(12, max_length=1000)
    assert len(ls.derive(12, max_length=5000)) == 4096
    assert MAX_LENGTH == 10**7 and LSystem("F", {"F": "FF"}).max_length == 10**7
    burst = LSystem("F", {"F": "F" * 100})  # the default limit, 10^7: step 4 would make 10^8
    with pytest.raises(ValueError, match="step 4 would make a string of 100,000,000 symbols, more than "
                                         "max_length = 10,000,000"):
        burst.derive(5)
    slow = LSystem("A(1)", ["A(x) -> A(x)A(x)"], max_length=100)
    with pytest.raises(ValueError, match="128 symbols, more than max_length = 100"):
        slow.derive(8)
    stoch = LSystem("F", ["F -> FF : 0.5", "F -> FFF : 0.5"], max_length=50)
    with pytest.raises(ValueError, match="more than max_length = 50"):
        stoch.derive(10, rng=np.random.default_rng(0))


def test_alternatives_need_rng_or_choices():
    ls = example("chapter 17.6")
    with pytest.raises(ValueError, match="'A' has 2 alternative productions; pass rng="):
        ls.derive(3)
    with pytest.raises(ValueError, match="not both"):
        ls.derive(3, rng=np.random.default_rng(0), choices=CHAPTER_CHOICES)
    with pytest.raises(ValueError, match="step 2 has 1 entries but the string has 2"):
        ls.derive(3, choices=[[], [0], [0]])
    with pytest.raises(ValueError, match=r"'A' has 2 alternatives \(0 to 1\); got 5"):
        ls.derive(2, choices=[[], [5]])
    with pytest.raises(ValueError, match="covers 2 step"):
        ls.derive(3, choices=[[], [0]])
    with pytest.raises(ValueError, match="numpy Generator or a non-negative integer seed"):
        ls.derive(3, rng=-42)
    with pytest.raises(ValueError, match="`n` must be an integer >= 0"):
        ls.derive(-1)
    with pytest.raises(ValueError, match="`axiom` must be a non-empty string"):
        LSystem("  ", {"A": "B"})
    with pytest.raises(ValueError, match="`stages` keys must be derivation steps >= 1"):
        LSystem("A", {"A": "B"}, stages={0: {"A": "C"}})
    with pytest.raises(ValueError, match="division by zero"):
        LSystem("A(0)", ["A(x) -> A(1/x)"]).derive(1)


@pytest.mark.parametrize("axiom", ["A(nan)", "A(inf)", "A(-inf)", "A(1e400)", "A(1j)", "A(0x10)"])
def test_axiom_parameters_must_be_finite_numbers(axiom):
    with pytest.raises(ValueError, match="`axiom` parameters must be"):
        LSystem(axiom, ["A(x) -> A(x)"])
    with pytest.raises(ValueError, match="`string` parameters must be"):
        LSystem("A(1)", ["A(x) -> A(x)"]).rewrite(axiom)


# -- bounded work -------------------------------------------------------------------------------------
@pytest.mark.parametrize("call, words", [
    (lambda ls: ls.derive(10**9), "`n` = 1,000,000,000 exceeds the limit 10,000"),
    (lambda ls: ls.derivation(10**9), "`n` = 1,000,000,000 exceeds the limit 10,000"),
    (lambda ls: ls.derivation(max_steps=10**9), "`max_steps` = 1,000,000,000 exceeds the limit"),
    (lambda ls: ls.derivation(max_steps=float("nan")), "`max_steps` must be an integer"),
    (lambda ls: ls.derivation(max_steps=float("inf")), "`max_steps` must be an integer"),
    (lambda ls: ls.derive(5.0), "`n` must be an integer >= 0"),
    (lambda ls: ls.derive(True), "`n` must be an integer >= 0"),
])
def test_step_counts_are_bounded_and_checked(call, words):
    with pytest.raises(ValueError, match=re.escape(words)):
        call(LSystem("AB", {"A": "B", "B": "A"}))


def test_a_grammar_that_does_not_grow_cannot_run_for_ever_on_a_long_string():
    ls = LSystem("AB" * 5_000_000, {"A": "B", "B": "A"})  # 10^7 symbols, swapped at every step
    with pytest.raises(ValueError, match=r"step 21 would bring this derivation to 210,000,000 symbols of work, "
                                         r"more than MAX_WORK = 200,000,000"):
        ls.derive(9000)
    assert lsystem_module.MAX_STEPS == 10_000 and lsystem_module.MAX_WORK == 2 * 10**8


@pytest.mark.parametrize("system, cost", [
    (LSystem("AB", {"A": "B", "B": "A"}), 1),
    (LSystem("AB", {"A": ["B", "C"], "B": "A", "C": "A"}), 50),
    (LSystem("AB", ["A : 1 > 0 -> B", "B -> A"]), 1000),
    (LSystem("A(1)B", ["A(x) -> B", "B -> A(2)"]), 1000),
    (LSystem("AB", ["B < A -> B", "A > B -> B"]), 1000),
])
def test_work_counts_the_slower_paths_heavier(system, cost, monkeypatch):
    monkeypatch.setattr(lsystem_module, "MAX_WORK", 2 * cost * 3)
    system.derive(3, rng=0)  # three steps of two symbols
    with pytest.raises(ValueError, match=f"each counting {cost}\\); derive fewer steps, or set "
                                         "sandbox.lsystems.lsystem.MAX_WORK higher"):
        system.derive(4, rng=0)
    with pytest.raises(ValueError, match="MAX_WORK"):
        system.rewrite("AB" * 4 if not system.parametric else "A(1)B" * 4, rng=0)


@pytest.mark.parametrize("build", [
    lambda: LSystem("F" * 10_000, {"F": "F" * 10_000}).derive(1),
    lambda: LSystem("F" * 10_000, {"F": ["F" * 10_000, "FF" * 5_000]}).derive(1, rng=0),
    lambda: LSystem("A(1)", ["A(x) -> " + "A(x)" * 1000]).derive(2, max_length=10**5),
    lambda: LSystem("A", ["A : 1 > 0 -> " + "A" * 1000]).derive(2, max_length=10**5),
])
def test_growth_is_refused_before_the_string_is_built(build):
    """Each would make 10^8 or 10^6 symbols; the length is computed first, nothing built."""
    peak, info = refusal_peak(build)
    assert "would make a string of" in str(info.value)
    assert peak < 3_000_000


# -- arguments checked at the public entry ---------------------------------------------------------
CHAPTER = example("chapter 17.6")


def test_an_integer_seed_is_a_generator_seed():
    plant = example("stochastic plant")
    assert plant.derive(4, rng=5) == plant.derive(4, rng=np.random.default_rng(5))
    assert plant.rewrite("FF", rng=np.int64(3)) == plant.rewrite("FF", rng=np.random.default_rng(3))


@pytest.mark.parametrize("entry, name", [
    (lambda: CHAPTER.derive(3, rng=-1), "rng"),
    (lambda: CHAPTER.derive(3, rng=1.5), "rng"),
    (lambda: CHAPTER.derive(3, rng=True), "rng"),
    (lambda: CHAPTER.derive(2, choices=5), "choices"),
    (lambda: CHAPTER.derive(2, choices=[[], 0]), "choices[1]"),
    (lambda: CHAPTER.derive(2, choices=[[], [0.7]]), "choices[1][0]"),
    (lambda: CHAPTER.derive(2, choices=[[], [float("nan")]]), "choices[1][0]"),
    (lambda: CHAPTER.derive(2, choices=[[], [-1]]), "choices[1][0]"),
    (lambda: CHAPTER.derive(2, max_length=1e6), "max_length"),
    (lambda: CHAPTER.rewrite(5), "string"),
    (lambda: CHAPTER.rewrite("A", step=-1, choices=[0]), "step"),
    (lambda: CHAPTER.rewrite("A", step=float("nan"), choices=[0]), "step"),
    (lambda: CHAPTER.rewrite("A", choices=[True]), "choices[0]"),
    (lambda: CHAPTER.rewrite("A", choices="0"), "choices"),
    (lambda: CHAPTER.productions_at(2.0), "step"),
    (lambda: CHAPTER.productions_at(1j), "step"),
    (lambda: CHAPTER.is_terminal(5), "string"),
    (lambda: CHAPTER.is_terminal("A", step=float("inf")), "step"),
    (lambda: LSystem("A", {"A": "B"}, stages=[1, 2]), "stages"),
    (lambda: LSystem("5", {5: "AB"}), "productions"),
    (lambda: LSystem("A", {"A": "B"}, ignore=5), "ignore"),
    (lambda: parse_stages(5), "text"),
    (lambda: LSystem("F", {"F": [("FF", float("nan")), ("F", 0.5)]}), "probability"),
])
def test_bad_arguments_are_refused_naming_the_parameter(entry, name):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning would mean the real part was taken
        with pytest.raises(ValueError) as info:
            entry()
    assert f"`{name}`" in str(info.value), str(info.value)


def test_numpy_numbers_are_numbers():
    assert CHAPTER.derive(np.int64(2), choices=np.array([[], [0]], dtype=object)) == "[+B]fA"
