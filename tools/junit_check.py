#!/usr/bin/env python3
"""Validate `dyad check --junit` reports against a JUnit XSD (Jenkins xunit's junit-10.xsd).

Usage: tools/junit_check.py SCHEMA.xsd REPORT.xml...

An independent check: the XML is parsed and validated by Python's `xmlschema`, not by
Dyad. Beyond the schema, the suite counts must add up (tests, failures, errors against the
cases), since CI systems show those numbers. Exit 0 when every report is valid.
"""

import sys
import xml.etree.ElementTree as ET

import xmlschema


def counts(path):
    root = ET.parse(path).getroot()
    problems = []
    totals = {"tests": 0, "failures": 0, "errors": 0}
    for suite in root.iter("testsuite"):
        cases = suite.findall("testcase")
        got = {
            "tests": len(cases),
            "failures": sum(len(c.findall("failure")) for c in cases),
            "errors": sum(len(c.findall("error")) for c in cases),
        }
        for k, v in got.items():
            totals[k] += v
            if suite.get(k) is None or int(suite.get(k)) != v:
                problems.append(f"suite {suite.get('name')}: {k}={suite.get(k)} but {v} cases say so")
        for c in cases:
            if c.get("time") is None:
                problems.append(f"case {c.get('name')} has no time")
            for f in c.findall("failure") + c.findall("error"):
                if not f.get("type") or not (f.text or "").strip():
                    problems.append(f"case {c.get('name')}: a {f.tag} without type or body text")
    for k, v in totals.items():
        if root.get(k) is not None and int(root.get(k)) != v:
            problems.append(f"testsuites: {k}={root.get(k)} but the suites add up to {v}")
    if totals["tests"] == 0:
        problems.append("no test case at all (CI would show 0 tests)")
    return problems, totals


def main():
    schema = xmlschema.XMLSchema(sys.argv[1])
    bad = 0
    for path in sys.argv[2:]:
        errors = [str(e).splitlines()[0] for e in schema.iter_errors(path)]
        problems, totals = counts(path)
        for p in errors + problems:
            print(f"{path}: {p}")
        bad += bool(errors or problems)
        if not (errors or problems):
            print(f"{path}: valid ({totals['tests']} tests, {totals['failures']} failures, {totals['errors']} errors)")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
