"""Print the executable cargo built for the target named argv[1], read from cargo's
`--message-format=json` on stdin (all of it, so that cargo never writes into a closed pipe)."""

import json
import sys

name = sys.argv[1]
messages = [json.loads(line) for line in sys.stdin]
paths = [m["executable"] for m in messages
         if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == name]
if not paths:
    sys.exit(f"cargo built no executable named {name!r}")
print(paths[0])
