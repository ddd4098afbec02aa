"""Errors are one clean line: no escaping exception, no raw user text, no warnings first.

Issue 18, deliverable 4: a ``format`` version too long for ``int()``; keys,
names, values and file names holding lone surrogates, control characters or
bidi overrides, printed to UTF-8 and ASCII streams; material constants
refused as a range error before any product overflows.
"""

from __future__ import annotations

import io
import json
import os
import warnings

import pytest

import tenseg.io as tio
from tenseg.errors import FileFormatError, OutputError, StructureError, TensegError
from tenseg.io.problems import printable, quote
from tenseg.topologies import regular_prism

BASE = {"format": "tenseg/1", "dim": 2, "nodes": [[0, 0], [1, 0]], "bars": [[0, 1]],
        "strings": []}


def _doc(**changes: object) -> dict[str, object]:
    d = dict(BASE)
    d.update(changes)
    return d


def _prints_cleanly(exc: BaseException) -> str:
    """The message, after checking it prints to a UTF-8 and to a strict ASCII stream."""
    text = str(exc)
    text.encode("utf-8")  # a raw lone surrogate raises UnicodeEncodeError here
    for encoding in ("utf-8", "ascii"):
        stream = io.TextIOWrapper(io.BytesIO(), encoding=encoding, errors="strict")
        print(exc, file=stream)
        stream.flush()
    assert text.isprintable(), text
    return text


# ------------------------------------------------------------- the version
def test_a_version_beyond_the_integer_digit_limit_is_a_format_error() -> None:
    with pytest.raises(FileFormatError) as info:
        tio.from_dict(_doc(format="tenseg/" + "9" * 4301))
    text = _prints_cleanly(info.value)
    assert text.startswith("format: ")
    assert "newer than this tenseg reads (tenseg/1)" in text
    assert len(text) < 200  # the 4,308 characters are cut


@pytest.mark.parametrize("fmt", ["tenseg/" + "0" * 5000 + "1", "tenseg/" + "0" * 5000])
def test_leading_zeros_do_not_make_a_version_newer(fmt: str) -> None:
    with pytest.raises(FileFormatError, match="is not a format this tenseg reads"):
        tio.from_dict(_doc(format=fmt))


def test_a_version_in_other_digits_is_not_read_as_a_number() -> None:
    # \d matches Arabic-Indic digits, which int() reads: "tenseg/٣" is not version 3
    with pytest.raises(FileFormatError, match="is not a format this tenseg reads"):
        tio.from_dict(_doc(format="tenseg/\u0663"))


def test_a_huge_version_in_a_json_file_is_a_format_error(tmp_path: os.PathLike[str]) -> None:
    path = os.path.join(tmp_path, "v.json")
    with open(path, "w") as f:
        f.write('{"format": "tenseg/' + "7" * 5000 + '", "dim": 2}')
    with pytest.raises(FileFormatError, match="newer than this tenseg reads"):
        tio.load(path)


# ----------------------------------------------------- user text in messages
@pytest.mark.parametrize("doc", [
    _doc(**{"\ud800": 1}),
    _doc(materials={"\ud800": {"density": 1}}),
    _doc(**{"x\u202eevil": 1}),
    _doc(**{"a\x1b[31mb": 1}),
    _doc(**{"a\nb": 1}),
    _doc(name="\ud800"),
    _doc(format="\ud800"),
    _doc(format="tenseg/1\u202e"),
    _doc(node_names=["\ud800", "b"]),
    _doc(nodes=[[0, "\ud800"], [1, 0]]),
], ids=["key", "nested-key", "bidi-key", "escape-key", "newline-key", "name", "format",
        "bidi-format", "node-name", "value"])
def test_messages_quoting_user_text_print_on_any_stream(doc: dict[str, object]) -> None:
    with pytest.raises(FileFormatError) as info:
        tio.from_dict(doc)
    text = _prints_cleanly(info.value)
    assert "\n" not in text


def test_a_json_file_with_a_surrogate_key_prints_cleanly(tmp_path: os.PathLike[str]) -> None:
    path = os.path.join(tmp_path, "k.json")
    with open(path, "w") as f:
        f.write('{"format": "tenseg/1", "\\ud800": 1, "dim": 2, "nodes": [], "bars": [],'
                ' "strings": []}')
    with pytest.raises(FileFormatError) as info:
        tio.load(path)
    assert "\\ud800" in _prints_cleanly(info.value)


def test_a_yaml_file_with_a_surrogate_key_prints_cleanly(tmp_path: os.PathLike[str]) -> None:
    path = os.path.join(tmp_path, "k.yaml")
    with open(path, "w") as f:
        f.write('format: tenseg/1\n"\\ud800": 1\ndim: 2\nnodes: []\nbars: []\nstrings: []\n')
    with pytest.raises(FileFormatError) as info:
        tio.load(path)
    _prints_cleanly(info.value)


def _undecodable(tmp_path: os.PathLike[str], name: bytes) -> str:
    """A path whose name holds bytes that are not UTF-8: os.fsdecode makes them surrogates."""
    return os.fsdecode(os.path.join(os.fsencode(tmp_path), name))


@pytest.mark.parametrize("content", [
    b'{"format": "tenseg/2"}',  # a problem inside the document
    b'{"format": ',  # not valid JSON
    b"\xff\xfe",  # not UTF-8
], ids=["document", "syntax", "encoding"])
def test_a_file_name_with_undecodable_bytes_prints_cleanly(tmp_path: os.PathLike[str],
                                                           content: bytes) -> None:
    path = _undecodable(tmp_path, b"\xff.json")
    with open(path, "wb") as f:
        f.write(content)
    with pytest.raises(FileFormatError) as info:
        tio.load(path)
    assert "\\udcff.json: " in _prints_cleanly(info.value)


def test_a_missing_file_with_undecodable_bytes_prints_cleanly(
        tmp_path: os.PathLike[str]) -> None:
    with pytest.raises(FileFormatError) as info:
        tio.load(_undecodable(tmp_path, b"missing\xff.json"))
    assert "does not exist" in _prints_cleanly(info.value)


def test_a_mat_file_with_undecodable_bytes_prints_cleanly(tmp_path: os.PathLike[str]) -> None:
    path = _undecodable(tmp_path, b"\xfe.mat")
    with open(path, "wb") as f:
        f.write(b"not a mat file")
    with pytest.raises(FileFormatError) as info:
        tio.load(path)
    assert "\\udcfe.mat" in _prints_cleanly(info.value)


@pytest.mark.parametrize("name", [b"nofolder\xff/x.json", b"x\xff.txt"])
def test_saving_to_an_undecodable_name_fails_cleanly(tmp_path: os.PathLike[str],
                                                      name: bytes) -> None:
    with pytest.raises((OutputError, FileFormatError)) as info:
        tio.save(regular_prism(3), _undecodable(tmp_path, name))
    assert "\\udcff" in _prints_cleanly(info.value)


def test_printable_escapes_only_what_cannot_be_shown() -> None:
    assert printable("plain ascii") == "plain ascii"
    assert printable("Brücke-é") == "Brücke-é"  # letters are kept
    assert printable("a\ud800b") == "a\\ud800b"
    assert printable("a\nb\tc\x1b") == "a\\nb\\tc\\x1b"
    assert printable("\u202eevil\u2066") == "\\u202eevil\\u2066"
    assert printable("\u2028\ufeff\u200b") == "\\u2028\\ufeff\\u200b"
    assert printable(os.fsdecode(b"\xff.json")) == "\\udcff.json"


def test_quote_cuts_long_text_and_says_how_long() -> None:
    assert quote("ab") == "'ab'"
    long = quote("x" * 1000)
    assert long.endswith("...' (1000 characters)") and len(long) < 90
    assert quote("\ud800") == "'\\ud800'"


def test_every_io_error_is_a_tenseg_error() -> None:
    # the version check used to let a ValueError out, which is not a FileFormatError
    with pytest.raises(TensegError):
        tio.loads(json.dumps(_doc(format="tenseg/" + "1" * 4400)))


def test_no_warning_is_emitted_by_a_refused_file() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(FileFormatError):
            tio.from_dict(_doc(nodes=[[1e308, 1e308], [-1e308, -1e308]], bars=[[0, 1]],
                               force_density=[1e308]))


# ---------------------------------------------------- long integer literals
def _yaml_with(value: str) -> str:
    return f"format: tenseg/1\ndim: 2\nnodes: [[0, {value}], [1, 0]]\nbars: [[0, 1]]\nstrings: []\n"


def test_a_yaml_octal_with_many_leading_zeros_is_its_value() -> None:
    # YAML 1.1 reads a leading 0 as octal; it used to be refused as "an integer of 1 digits"
    s = tio.loads(_yaml_with("0" * 5000 + "7"), "yaml")
    assert s.nodes[1, 0] == 7


@pytest.mark.parametrize(("value", "digits"), [("1_" * 3000 + "1", 3001),
                                                ("9" * 5000 + ":30", 5000),
                                                ("-" + "9" * 4301, 4301)])
def test_a_long_yaml_integer_counts_its_digits(value: str, digits: int) -> None:
    with pytest.raises(FileFormatError, match=f"nodes/0/1: an integer of {digits} digits"):
        tio.loads(_yaml_with(value), "yaml")


# -------------------------------------------------------- material constants
@pytest.mark.parametrize(("values", "message"), [
    ((1e308, 1e308, 1e-308), "material 'x': density must lie within 1e-50..1e+50 (SI units); "
                             "got 1e+308"),
    ((1.0, 1e51, 1.0), "material 'x': youngs_modulus must lie within 1e-50..1e+50 (SI units); "
                       "got 1e+51"),
    ((1.0, 1.0, 1e-60), "material 'x': yield_strength must lie within 1e-50..1e+50 (SI units); "
                        "got 1e-60"),
    ((float("nan"), 1.0, 1.0), "material 'x': density must be a positive finite number (SI "
                               "units); got nan"),
])
def test_material_constants_are_bounded_when_the_material_is_made(
        values: tuple[float, float, float], message: str) -> None:
    from tenseg import Material
    from tenseg.errors import StructureError

    with pytest.raises(StructureError) as info:
        Material("x", *values)
    assert str(info.value) == message


def test_the_bounds_of_a_material_are_included() -> None:
    from tenseg import Material

    m = Material("x", 1e-50, 1e50, 1e50)
    assert (m.density, m.youngs_modulus, m.yield_strength) == (1e-50, 1e50, 1e50)
    assert isinstance(Material("y", 1, 2, 3).density, float)


def test_a_material_of_a_file_beyond_the_range_is_refused_at_its_path() -> None:
    doc = _doc(materials={"m": {"density": 1.0, "youngs_modulus": 1e300,
                                "yield_strength": 1.0}}, member_materials=["m"])
    with pytest.raises(FileFormatError, match=r"^materials/m: material 'm': youngs_modulus "
                                              r"must lie within 1e-50\.\.1e\+50"):
        tio.from_dict(doc)


def _cli(*argv: str) -> tuple[int, list[str]]:
    """Run the command with every warning an error: a warning printed would be an exit 1."""
    from click.testing import CliRunner

    from tenseg.cli import main

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = CliRunner().invoke(main, list(argv))
    return res.exit_code, res.output.splitlines()


@pytest.mark.parametrize("family", ["clothesline", "tbar", "dbar", "michell"])
def test_a_design_with_huge_material_constants_is_one_line(family: str) -> None:
    # was: a RuntimeWarning (overflow in sizing.py) before the error, for clothesline --verify
    code, lines = _cli("design", family, "--material", "x:1e308,1e308,1e-308", "--verify")
    assert code == 2, lines
    assert len(lines) == 1 and "density must lie within 1e-50..1e+50" in lines[0], lines


def test_a_command_names_the_material_option() -> None:
    code, lines = _cli("analyze", "prism", "--material", "x:1,1,1e308")
    assert (code, lines) == (2, ["error: --material 'x': yield_strength must lie within "
                                 "1e-50..1e+50 (SI units); got 1e+308"])


def test_a_numpy_wall_guard_is_shown_as_a_number() -> None:
    import numpy as np

    from tenseg.dynamics.integrate import RK4
    from tenseg.errors import StructureError

    with pytest.raises(StructureError) as info:
        RK4(1e-3, max_wall_s=np.float64("nan"))
    assert str(info.value).startswith("max_wall_s = nan is outside (0, inf]")


@pytest.mark.parametrize(("args", "words"), [
    (["generate", "pinned-rod", "--radius", "1e300"], "pinned-rod --radius 1e+300 is beyond 1e50"),
    (["generate", "clothesline", "--h", "1e-300"], "clothesline --h 1e-300 is below 1e-50"),
    (["analyze", "uss-dbar", "--length", "1e308"], "uss-dbar --length 1e+308 is beyond 1e50"),
    (["draw", "snelson-tower", "--h", "-1e308", "-o", "x.png"],
     "snelson-tower --h -1e+308 is beyond 1e50"),
])
def test_every_command_checks_a_generator_s_magnitudes_before_building(args, words, tmp_path,
                                                                        monkeypatch):
    # the fuzzing found RuntimeWarnings printed before the error (an overflow inside the
    # generator); the range is checked where every command resolves its target
    import warnings

    from click.testing import CliRunner

    from tenseg.cli import main

    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = CliRunner().invoke(main, args)
    assert res.exit_code == 2 and res.output.splitlines() == [f"error: {words}" + res.output[
        len(f"error: {words}"):].rstrip("\n")], res.output
    assert len(res.output.splitlines()) == 1 and words in res.output


@pytest.mark.parametrize("name", ["\udcff", "a\tb", "x\u202ey", "", " ", "n" * 101])
def test_a_material_name_must_be_printable(name):
    from tenseg.materials import Material, material_named

    with pytest.raises(StructureError, match=r"material name .* must be printable text of 1 to "
                                             r"100 characters"):
        Material(name, 1.0, 1.0, 1.0)
    if name.strip():
        with pytest.raises(StructureError, match="must be printable text"):
            material_named(f"{name}:7862,2e11,7e8")
    assert Material("aluminium 6061-T6 (é)", 2700.0, 7e10, 2.7e8).name.startswith("alu")


def test_huge_integers_are_named_by_their_size():
    from tenseg.cli import parse_number
    from tenseg.validation import check_int

    with pytest.raises(StructureError, match=r"--save-every expects an integer; got an integer "
                                             r"of 5,000 digits$"):
        parse_number("--save-every", int, "9" * 5000)
    with pytest.raises(StructureError, match=r"--n must be an integer >= 1 \(x\); got a negative "
                                             r"integer of about 501 digits$"):
        check_int("--n", -(10**500), 1, "x")
    assert check_int("--n", 10**400, 1) == 10**400  # no float conversion on the way
    with pytest.raises(StructureError, match=r"got 'x999.*\.\.\.'$"):
        parse_number("--n", int, "x" + "9" * 500)
