#!/usr/bin/env python3
"""Validates campaign specs against campaigns/schema/campaign.schema.json.

Usage: check_schema.py SCHEMA SPEC...   (exit 0: all valid; 1: a spec is
invalid, each problem printed as "SPEC: /json/path: message"; 2: bad schema)
Needs the Debian package python3-jsonschema (scripts/setup.sh).
"""
import json
import sys

import jsonschema


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1]) as handle:
        schema = json.load(handle)
    validator_class = jsonschema.validators.validator_for(schema)
    try:
        validator_class.check_schema(schema)
    except jsonschema.exceptions.SchemaError as error:
        print(f"{argv[1]}: not a valid JSON Schema: {error.message}", file=sys.stderr)
        return 2
    validator = validator_class(schema)
    status = 0
    for path in argv[2:]:
        try:
            with open(path) as handle:
                document = json.load(handle)
        except (OSError, ValueError) as error:
            print(f"{path}: /: cannot read JSON: {error}")
            status = 1
            continue
        for error in sorted(validator.iter_errors(document), key=lambda e: list(e.absolute_path)):
            pointer = "/" + "/".join(str(part) for part in error.absolute_path)
            print(f"{path}: {pointer}: {error.message}")
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
