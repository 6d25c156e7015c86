#!/usr/bin/python3
"""Writes the seed corpus of the fuzz harnesses (fuzz/corpus/<harness>/).

Usage: fuzz/make_corpus.py AXZB_BINARY

Valid inputs come from `axzb simulate` (compacted, joint angles dropped);
malformed variants break one rule of docs/formats.md each. calibrate_fuzzer
inputs are two header bytes (method index, option flags; see
calibrate_fuzzer.cc) followed by the JSON. Files that the fuzzers add later
are named by their hash and can sit beside these.
"""
import copy
import json
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
NUM_METHODS = 9  # len(AllMethods()) when written; the harness takes it mod n


def simulate(binary, *args):
    out = subprocess.run([binary, "simulate", *args], check=True,
                         capture_output=True, text=True).stdout
    doc = json.loads(out)
    doc.get("simulation", {}).pop("joints_deg", None)
    return doc


def dump(doc):
    return json.dumps(doc, separators=(",", ":"))


def variants(base):
    """(name, text) of malformed or degenerate inputs derived from `base`."""
    text = dump(base)
    out = [("truncated", text[: len(text) // 2]),
           ("top_level_array", dump(base["pairs"])),
           ("pairs_not_array", dump({"pairs": {"A": 1}})),
           ("empty_pairs", dump({"pairs": []})),
           ("nan_literal", text.replace(dump(base["pairs"][0]["A"][0][3]), "NaN", 1)),
           ("overflow", text.replace(dump(base["pairs"][0]["A"][0][3]), "1e999", 1)),
           ("deep_nesting", "[" * 2000 + "]" * 2000)]

    def edit(name, change):
        doc = copy.deepcopy(base)
        change(doc)
        out.append((name, dump(doc)))

    edit("missing_B", lambda d: d["pairs"][1].pop("B"))
    edit("three_rows", lambda d: d["pairs"][0]["A"].pop())
    edit("string_entry", lambda d: d["pairs"][0]["B"][1].__setitem__(2, "0.5"))
    edit("bottom_row", lambda d: d["pairs"][2]["A"][3].__setitem__(0, 1e-3))
    edit("reflection", lambda d: [row.__setitem__(0, -row[0]) for row in d["pairs"][0]["B"][:3]])
    edit("scaled_rotation", lambda d: [row.__setitem__(c, 2 * row[c]) for row in d["pairs"][1]["A"][:3] for c in range(3)])
    edit("huge_translation", lambda d: d["pairs"][0]["A"][1].__setitem__(3, 1e300))
    edit("noise_negative", lambda d: d.__setitem__("noise", {"A": {"rotation_deg": -1, "translation": 0}}))
    edit("noise_not_object", lambda d: d.__setitem__("noise", [1, 2]))
    edit("one_pair", lambda d: d.__setitem__("pairs", d["pairs"][:1]))
    edit("same_pair_repeated", lambda d: d.__setitem__("pairs", [d["pairs"][0]] * 4))
    edit("pure_translations", lambda d: [p[k][r].__setitem__(c, float(r == c))
                                         for p in d["pairs"] for k in "AB"
                                         for r in range(3) for c in range(3)])
    return out


def write(directory, name, data):
    directory.mkdir(parents=True, exist_ok=True)
    (directory / name).write_bytes(data)


def main():
    binary = sys.argv[1]
    valid = [("case1_n4", simulate(binary, "--case", "1", "-n", "4", "--seed", "1")),
             ("case4_n6_m", simulate(binary, "--case", "4", "-n", "6", "--seed", "2", "--units", "m")),
             ("case2_n3", simulate(binary, "--case", "2", "-n", "3", "--seed", "3"))]
    parse_dir = HERE / "corpus" / "parse_fuzzer"
    calib_dir = HERE / "corpus" / "calibrate_fuzzer"
    for name, doc in valid:
        write(parse_dir, f"valid_{name}.json", dump(doc).encode())
    bad = variants(valid[1][1])
    for name, text in bad:
        write(parse_dir, f"bad_{name}.json", text.encode())
    for m in range(NUM_METHODS):
        for k, (name, doc) in enumerate(valid[:2]):
            # Flags: plain for the first input, robust (bit 2) for the second.
            write(calib_dir, f"valid_{name}_m{m}", bytes([m, 4 * k]) + dump(doc).encode())
    for k, (name, text) in enumerate(bad):
        write(calib_dir, f"bad_{name}", bytes([k % NUM_METHODS, 0]) + text.encode())


if __name__ == "__main__":
    main()
