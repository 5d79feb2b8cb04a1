"""Ctrl-C cancels a long call within a second, and the module stays usable."""
import os
import signal
import threading
import time

import pushgrasp
import pytest

from conftest import SCENARIOS


def interrupt_after(seconds):
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


@pytest.mark.parametrize("call", ["evaluate", "rank", "plan", "tradeoff"])
def test_sigint_cancels_within_a_second(call):
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    long_calls = {  # each takes minutes if not cancelled
        "evaluate": lambda: pushgrasp.evaluate(scenario, samples=10_000_000, keep_samples=False),
        "rank": lambda: pushgrasp.rank(scenario, budget=10_000_000),
        "plan": lambda: pushgrasp.plan(scenario, budget=10_000_000),
        "tradeoff": lambda: pushgrasp.tradeoff(scenario, budget=10_000_000),
    }
    timer = interrupt_after(0.3)
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        long_calls[call]()
    elapsed = time.monotonic() - started
    timer.join()
    assert elapsed < 1.3, f"{call} took {elapsed:.2f} s to stop"
    # Still usable, and the same as ever.
    assert pushgrasp.evaluate(scenario, samples=50, seed=1).to_dict()["successes"] == \
        pushgrasp.evaluate(scenario, samples=50, seed=1).to_dict()["successes"]


def test_other_python_threads_run_during_a_call():
    """The GIL is released: a Python thread counts while evaluate runs."""
    scenario = pushgrasp.load_scenario(SCENARIOS[0])
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    started = time.monotonic()
    pushgrasp.evaluate(scenario, samples=3000, threads=1, keep_samples=False)
    elapsed = time.monotonic() - started
    stop.set()
    thread.join()
    assert len(ticks) > 0.2 * elapsed / 0.001
