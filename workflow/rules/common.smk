# Configuration checks and helpers shared by the rules. The config is checked (schema, then
# the model's domain) before any job is built: a bad value stops the run with a message
# naming the key, the value and what is allowed.
from pathlib import Path

import numpy as np

from snakemake.utils import validate

from flexarm import config as fxconfig
from flexarm.compare import load_published

try:
    CFG = fxconfig.check(
        config,
        fxconfig.load_schema(workflow.source_path("../schemas/config.schema.yaml")),
        published=load_published(config.get("published_tables", "data/published_tables.yaml")),
    )
except fxconfig.ConfigError as exc:
    raise WorkflowError(f"Invalid configuration: {exc}") from None
validate(config, schema="../schemas/config.schema.yaml")

CONFIG_HASH = fxconfig.config_hash(CFG)
STUDIES = list(CFG["studies"])  # config order: the report follows it


def chunk_ids(study):
    return range(len(fxconfig.chunks(CFG, study)))


def chunk_params(wildcards):
    """The points of one chunk (all five parameters), so that editing one study's grid
    reruns only that study's jobs."""
    study = CFG["studies"][wildcards.study]
    start, stop = fxconfig.chunks(CFG, wildcards.study)[int(wildcards.chunk)]
    grid = fxconfig.study_grid(study)
    return {
        "start": start,
        "grid": {k: [float(x) for x in v[start:stop]] for k, v in grid.items()},
        "n_modes": study["n_modes"],
        "varies": study["vary"],
    }


def study_chunks(wildcards):
    study = CFG["studies"][wildcards.study]
    return [
        f"results/chunks/{wildcards.study}/{model}/{i:04d}.nc"
        for model in study["models"]
        for i in chunk_ids(wildcards.study)
    ]


def _code_hash():
    """Hash of the flexarm package's sources: a rule with ``params: code=CODE_HASH``
    reruns when the package changes (Snakemake tracks only the scripts' own code)."""
    import hashlib

    h = hashlib.sha256()
    for path in sorted(Path(workflow.basedir, "flexarm").glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    return h.hexdigest()[:16]


CODE_HASH = _code_hash()
