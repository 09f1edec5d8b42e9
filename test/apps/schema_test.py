# SPDX-License-Identifier: BSD-3-Clause
"""Every JSON Lines record the commands write validates against docs/schema.json.

Usage: /usr/bin/python3 schema_test.py SCHEMA FILE.jsonl...  (Debian's python3-jsonschema)
"""
import json
import sys

import jsonschema


def main(argv):
    with open(argv[1], encoding="utf-8") as f:
        schema = json.load(f)
    validator = jsonschema.Draft202012Validator(schema)
    records = 0
    for path in argv[2:]:
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                errors = list(validator.iter_errors(json.loads(line)))
                if errors:
                    print(f"FAILED: {path}:{number}: {errors[0].message[:300]}")
                    return 1
                records += 1
    print(f"schema: {records} records of {len(argv) - 2} files valid")
    return 0 if records > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
