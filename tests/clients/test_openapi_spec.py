#!/usr/bin/env python3
"""The served OpenAPI document is valid OpenAPI 3.0, by an independent validator.

    python3 tests/clients/test_openapi_spec.py path/to/icedem

Starts `icedem serve`, fetches GET /v1/openapi.json and checks it with
openapi-spec-validator (pip; scripts/setup.sh --test installs it where pip reaches its
registry). A control first: the same document with one schema made invalid in a way
only OpenAPI 3.0 forbids (a numeric exclusiveMinimum, as in 3.1) must be refused, so
the validator is known to be checking 3.0. Without the package the test exits 77,
which CTest reports as skipped, with the reason on stdout (the C++ test
OpenApiScenario.TheDocumentIsWellFormedOpenApi30 checks the document's structure in
any case).
"""

import copy
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "cli"))
import icedem_server  # noqa: E402

SKIP = 77  # SKIP_RETURN_CODE in tests/cli/CMakeLists.txt


def main():
    try:
        from openapi_spec_validator import validate
        from openapi_spec_validator.validation.exceptions import OpenAPIValidationError
    except ImportError as e:
        print("SKIPPED: openapi-spec-validator is not installed for %s (%s); "
              "scripts/setup.sh --test installs it where pip reaches its registry"
              % (sys.executable, e))
        return SKIP
    server = icedem_server.Server(sys.argv[1])
    server.start()
    try:
        doc = server.get("/v1/openapi.json")
    finally:
        assert server.stop() == 0

    broken = copy.deepcopy(doc)
    concentration = broken["components"]["schemas"]["MooredIceRequest"]["properties"]["concentration"]
    concentration["exclusiveMaximum"] = 1  # OpenAPI 3.1's form; 3.0 takes only a boolean
    try:
        validate(broken)
        print("FAIL: the validator took a numeric exclusiveMaximum in an OpenAPI 3.0 document")
        return 1
    except OpenAPIValidationError as e:
        print("ok: the control is refused: ...%s" % str(e).splitlines()[0][-60:])

    try:
        validate(doc)
    except OpenAPIValidationError as e:
        print("FAIL: GET /v1/openapi.json is not valid OpenAPI %s:\n%s" % (doc.get("openapi"), e))
        return 1
    print("ok: GET /v1/openapi.json is valid OpenAPI %s (%d paths, %d schemas)"
          % (doc["openapi"], len(doc["paths"]), len(doc["components"]["schemas"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
