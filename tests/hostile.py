"""A model whose names hold every sequence that could break the report's HTML."""

import tomllib

from tests.conftest import EXAMPLES

#: Each name holds a comment opener, a script tag, a script end, a link or an image.
BODY = '<!--<script>genset'
RAFT = '</script><b>raft'
ISOLATOR = '<a href="https://example.com/">U1</a>'
OTHER_ISOLATOR = '<img src=x onerror="window.__hostile = 1">L1'
LOAD_CASE = '<script>window.__hostile = 2</script> lateral'
FORCING = '<img src=y onerror="window.__hostile = 3"> firing'
NAMES = (BODY, RAFT, ISOLATOR, OTHER_ISOLATOR, LOAD_CASE, FORCING)
RENAMES = {"genset": BODY, "raft": RAFT, "U1": ISOLATOR, "L1": OTHER_ISOLATOR}


def hostile_model() -> dict:
    """The genset example with its bodies, two isolators, a load case and a forcing renamed."""
    data = tomllib.loads((EXAMPLES / "genset_on_raft.toml").read_text(encoding="utf-8"))

    def rename(value):
        if isinstance(value, dict):
            return {rename(k): rename(v) for k, v in value.items()}
        if isinstance(value, list):
            return [rename(v) for v in value]
        if isinstance(value, str):
            body, dot, rest = value.partition(".")
            return RENAMES.get(value, RENAMES.get(body, body) + dot + rest)
        return value

    data = rename(data)
    data["load_cases"][0]["name"] = LOAD_CASE
    data["forcing"][1]["name"] = FORCING
    return data
