"""What a release carries agrees with itself: licence, citation, changelog, Python."""

from __future__ import annotations

import hashlib
import re
import sys
import tomllib
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
LICENSE = (ROOT / "LICENSE").read_text()
CHANGELOG = (ROOT / "CHANGELOG.md").read_text()
CITATION = yaml.safe_load((ROOT / "CITATION.cff").read_text())
PAPER = "Manipulator control on a mobile robot"
APACHE_2_TERMS_SHA256 = (
    "59d8f0ba87ad9a2f1a431123c8d16646e5b89ba53653e818f16d136d77263c99"
)


def _words(text: str) -> str:
    return " ".join(text.split())


def test_license_is_the_whole_apache_2_text_and_pyproject_says_so():
    assert PROJECT["license"] == {"text": "Apache-2.0"}
    classifiers = PROJECT["classifiers"]
    assert "License :: OSI Approved :: Apache Software License" in classifiers
    text = _words(LICENSE)
    assert text.startswith("Apache License Version 2.0, January 2004")
    # Every section, in order, and the end of the terms.
    headings = [
        "1. Definitions.",
        "2. Grant of Copyright License.",
        "3. Grant of Patent License.",
        "4. Redistribution.",
        "5. Submission of Contributions.",
        "6. Trademarks.",
        "7. Disclaimer of Warranty.",
        "8. Limitation of Liability.",
        "9. Accepting Warranty or Additional Liability.",
        "END OF TERMS AND CONDITIONS",
        "APPENDIX: How to apply the Apache License to your work.",
    ]
    places = [text.find(h) for h in headings]
    assert -1 not in places and places == sorted(places)
    # Sentences near the start, middle and end of the terms, as Apache wrote them.
    for sentence in (
        '"License" shall mean the terms and conditions for use, reproduction, '
        "and distribution as defined by Sections 1 through 9 of this document.",
        '(d) If the Work includes a "NOTICE" text file as part of its '
        "distribution, then any Derivative Works that You distribute must include "
        "a readable copy of the attribution notices contained within such NOTICE "
        "file,",
        "and hold each Contributor harmless for any liability incurred by, or "
        "claims asserted against, such Contributor by reason of your accepting "
        "any such warranty or additional liability.",
    ):
        assert sentence in text
    # The terms word for word: SHA-256 of Apache's text from its first word to
    # "END OF TERMS AND CONDITIONS", spaces collapsed, as computed from an
    # independent copy (the one s3transfer ships in its wheel).
    end = "END OF TERMS AND CONDITIONS"
    terms = text[: text.index(end) + len(end)]
    assert hashlib.sha256(terms.encode()).hexdigest() == APACHE_2_TERMS_SHA256


def test_citation_names_this_version_and_the_paper():
    assert CITATION["cff-version"] == "1.2.0"
    assert CITATION["type"] == "software"
    assert CITATION["title"] == PROJECT["name"]
    assert CITATION["version"] == PROJECT["version"]
    assert CITATION["license"] == PROJECT["license"]["text"]
    paper = CITATION["preferred-citation"]
    assert paper["title"] == PAPER
    assert [a["family-names"] for a in paper["authors"]] == ["Gomes", "Ferreira"]
    assert "doi" not in paper  # the paper's text gives none; none is made up


def test_changelog_has_unreleased_and_this_version_dated_as_the_citation():
    headings = re.findall(r"^## \[([^\]]+)\](?: - (\S+))?$", CHANGELOG, re.M)
    assert headings[0] == ("Unreleased", "")
    dated = dict(headings[1:])
    assert PROJECT["version"] in dated
    assert dated[PROJECT["version"]] == str(CITATION["date-released"])


def test_requires_python_starts_at_the_python_ci_runs():
    # CI (.ci/run) runs the suite on this machine's interpreter.
    running = f"{sys.version_info.major}.{sys.version_info.minor}"
    assert PROJECT["requires-python"] == f">={running}"
    assert f"Programming Language :: Python :: {running}" in PROJECT["classifiers"]
    tools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]
    assert tools["ruff"]["target-version"] == "py" + running.replace(".", "")
    assert tools["mypy"]["python_version"] == running


def test_make_installs_every_extra_the_suite_and_the_docs_need():
    extras = PROJECT["optional-dependencies"]
    assert set(extras) >= {"fast", "sweeps", "robots", "all", "docs", "test"}
    assert extras["all"] == ["mobile-pointer[fast,sweeps,robots]"]
    makefile = (ROOT / "Makefile").read_text()
    assert '-e ".[all,test,docs]"' in makefile
    assert "mkdocs build --strict" in makefile
