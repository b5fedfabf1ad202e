"""Throttle: immediate without a loop; merges a burst into one trailing call with a loop.

Each case runs in its own thread, so an event loop left running elsewhere in the test
session (Playwright's) cannot change what the thread sees.
"""

import asyncio
import threading

import pytest

from widgets.base.throttle import Debounce, Throttle


def in_fresh_thread(fn):
    result = {}

    def target():
        try:
            result["value"] = fn()
        except BaseException as exc:  # re-raised in the test's thread
            result["error"] = exc

    thread = threading.Thread(target=target)
    thread.start()
    thread.join(10)
    if "error" in result:
        raise result["error"]
    return result["value"]


def test_without_an_event_loop_every_call_runs():
    def scenario():
        calls = []
        throttle = Throttle(calls.append, interval=10.0)
        for i in range(5):
            throttle(i)
        return calls

    assert in_fresh_thread(scenario) == [0, 1, 2, 3, 4]


def test_a_burst_becomes_first_and_last_call():
    def scenario():
        calls = []

        async def burst():
            throttle = Throttle(calls.append, interval=0.05)
            for i in range(20):
                throttle(i)
            await asyncio.sleep(0.15)

        asyncio.run(burst())
        return calls

    assert in_fresh_thread(scenario) == [0, 19]


def test_debounce_runs_once_after_the_burst_with_the_last_arguments():
    def scenario():
        calls = []

        async def burst():
            later = Debounce(calls.append, wait=0.05)
            for i in range(20):
                later(i)
            assert later.pending and calls == []
            await asyncio.sleep(0.15)
            later("flushed")
            later.flush()  # runs now, and only once
            await asyncio.sleep(0.1)
            later("dropped")
            later.cancel()
            await asyncio.sleep(0.1)

        asyncio.run(burst())
        return calls

    assert in_fresh_thread(scenario) == [19, "flushed"]


def test_debounce_without_a_loop_calls_or_skips():
    def scenario():
        calls = []
        Debounce(calls.append, without_loop="call")(1)
        Debounce(calls.append, without_loop="skip")(2)
        return calls

    assert in_fresh_thread(scenario) == [1]
    with pytest.raises(ValueError, match="without_loop"):
        Debounce(print, without_loop="later")
