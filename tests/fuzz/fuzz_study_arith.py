#!/usr/bin/python3
"""Fuzz the study file's arithmetic (gmix study's `set:` values): random expressions over
numbers, axis names, + - * / ** and the allowed functions, some of them absurd on purpose
(huge powers, deep nesting, division by zero, unknown names, garbage). Every expression must
either give a number or raise the tool's own StudyError within a second: never hang, never
leak another exception. A fixed seed, so every machine explores the same inputs.
usage: fuzz_study_arith.py SOURCE_DIR [N]"""
import random
import signal
import sys


def main(src, n):
    sys.path.insert(0, f"{src}/apps/study")
    import gmix_study as g
    rng = random.Random(20261221)
    names = {"n": 40, "fill": 0.4, "rpm": 60, "big": 10**6}
    atoms = ["0", "1", "2", "10", "0.5", "1e300", "1e-300", "64", "65", "-3", "n", "fill",
             "rpm", "big", "pi", "nope", "(", ")", "'x'", "[1]", "__import__"]
    ops = ["+", "-", "*", "/", "**", "**", "%", "//"]

    def expr(d):
        r = rng.random()
        if d > 6 or r < 0.3:
            return rng.choice(atoms)
        if r < 0.45:
            f = rng.choice(["sqrt", "min", "max", "round", "int", "float", "abs"])
            return f"{f}({expr(d + 1)}, {expr(d + 1)})" if f in ("min", "max") else \
                f"{f}({expr(d + 1)})"
        if r < 0.5:
            return "-" + expr(d + 1)
        return f"({expr(d + 1)} {rng.choice(ops)} {expr(d + 1)})"

    def alarm(_s, _f):
        raise TimeoutError

    signal.signal(signal.SIGALRM, alarm)
    kinds = {"number": 0, "refused": 0}
    fixed = ["n**10**10", "10**64**64", "(10**64)**64", "2**1000", "9**9**9", "n" + "**2" * 50,
             "(" * 200 + "1" + ")" * 200, "-" * 5000 + "1", "(" * 5000 + "1" + ")" * 5000, "1/0", "1e300*1e300", "sqrt(-1)"]
    for k in range(n):
        e = fixed[k] if k < len(fixed) else expr(0)
        signal.alarm(1)
        try:
            v = g.arith(e, names, "fuzz")
            if not isinstance(v, (int, float)) or (isinstance(v, int) and abs(v) > 1e300):
                print(f"FAILED: '{e}' gave {type(v).__name__} {str(v)[:40]}")
                return 1
            kinds["number"] += 1
        except g.StudyError:
            kinds["refused"] += 1
        except TimeoutError:
            print(f"FAILED: '{e}' took more than 1 s")
            return 1
        except Exception as x:  # noqa: BLE001 - the point of the fuzzer
            print(f"FAILED: '{e}' raised {type(x).__name__}: {x}")
            return 1
        finally:
            signal.alarm(0)
    print(f"{n} passed, 0 failed ({kinds['number']} numbers, {kinds['refused']} refused)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 3000))
