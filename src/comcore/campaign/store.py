"""The results folder: the spec, the planner, one Parquet file per finished chunk, the final tables.

``RESULTS_DIR/spec.yaml`` is the campaign's spec; ``made_by.json`` the planner that makes its
rows (:mod:`~comcore.campaign.made_by`: comcore's version and a digest of its sources; the
folder is resumed only by that planner, and ``results.parquet`` carries it in its metadata,
keys ``comcore`` and ``comcore_sources``); ``chunks/<family>--<start>.parquet``
each chunk's rows, written atomically (temp file and rename) as soon as the chunk is
done; ``results.parquet`` and ``results.csv`` the whole table, rebuilt from the chunks
(sorted by family order and index, one row per scene) when the campaign completes. A
restarted campaign runs only the chunks with no file; a chunk file is never half-written,
so nothing is lost and nothing is counted twice.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import yaml

from comcore.campaign.evaluate import COLUMNS
from comcore.campaign.made_by import describe
from comcore.campaign.spec import CampaignSpec, spec_from_mapping
from comcore.errors import InputError
from comcore.io.atomic import make_folder, write_bytes_atomic, write_text_atomic
from comcore.io.documents import read_document

__all__ = ["ResultStore"]


MADE_BY = "made_by.json"


def _schema(planner: dict[str, str] | None = None):  # type: ignore[no-untyped-def]
    import pyarrow as pa

    kinds = {"str": pa.string(), "int": pa.int64(), "float": pa.float64(), "bool": pa.bool_()}
    meta = None if planner is None else {"comcore": planner["comcore"], "comcore_sources": planner["sources"]}
    return pa.schema([(name, kinds[kind]) for name, kind in COLUMNS], metadata=meta)


class ResultStore:
    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.chunk_dir = self.root / "chunks"
        self.planner: dict[str, str] | None = None  # (set by open)

    def open(self, spec_doc: dict[str, Any], planner: dict[str, str]) -> None:
        """Start a campaign in this folder, or resume it; a folder of another campaign, or of this
        campaign made by another planner than ``planner`` (:func:`~comcore.campaign.made_by.made_by`),
        is refused before anything is written."""
        spec_file, planner_file = self.root / "spec.yaml", self.root / MADE_BY
        text = yaml.safe_dump(spec_doc, sort_keys=True)
        if spec_file.exists() and yaml.safe_load(spec_file.read_text()) != yaml.safe_load(text):
            raise InputError(str(self.root), "spec.yaml", "this folder holds another campaign's results")
        if planner_file.exists():
            recorded = self._recorded(planner_file)
            if recorded != planner:
                raise InputError(
                    str(planner_file),
                    "comcore",
                    f"these results were made by {describe(recorded)}, this is {describe(planner)}: resuming "
                    "would mix two planners' rows; give a new results folder",
                )
        elif self.chunk_dir.is_dir() and any(self.chunk_dir.glob("*.parquet")):
            raise InputError(
                str(self.root),
                MADE_BY,
                "missing: these results were made by a comcore that did not record itself, so resuming could "
                "mix two planners' rows; give a new results folder",
            )
        if not spec_file.exists():
            write_text_atomic(spec_file, text)
        if not planner_file.exists():
            write_text_atomic(planner_file, json.dumps(planner, indent=2, sort_keys=True) + "\n")
        self.planner = planner
        make_folder(self.chunk_dir)

    @staticmethod
    def _recorded(planner_file: Path) -> dict[str, str]:
        doc = read_document(planner_file)
        if not (isinstance(doc, dict) and all(isinstance(doc.get(k), str) for k in ("comcore", "sources"))):
            raise InputError(str(planner_file), None, "not comcore's: needs the strings 'comcore' and 'sources'")
        return {"comcore": doc["comcore"], "sources": doc["sources"]}

    @classmethod
    def planner_of(cls, root: str | Path) -> dict[str, str] | None:
        """The planner a results folder records (``None``: one made before comcore recorded it)."""
        f = Path(root) / MADE_BY
        return cls._recorded(f) if f.exists() else None

    def chunk_path(self, family: str, start: int) -> Path:
        return self.chunk_dir / f"{family}--{start:09d}.parquet"

    def done(self, family: str, start: int) -> bool:
        return self.chunk_path(family, start).exists()

    def write_chunk(self, family: str, start: int, rows: list[dict[str, Any]]) -> None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_pylist(rows, schema=_schema(self.planner))
        buf = io.BytesIO()
        pq.write_table(table, buf)
        write_bytes_atomic(self.chunk_path(family, start), buf.getvalue())

    def finalise(self, spec: CampaignSpec) -> int:
        """Write results.parquet and results.csv from the chunks of ``spec``; the number of rows."""
        import pyarrow as pa
        import pyarrow.csv as pacsv
        import pyarrow.parquet as pq

        tables = [pq.read_table(self.chunk_path(f, s)) for f, s, _ in spec.chunks()]
        # (a chunk written before a column was added has none: it reads null there)
        table = pa.concat_tables(tables, promote_options="default") if tables else _schema().empty_table()
        order = {f.name: k for k, f in enumerate(spec.families)}
        rows = sorted(table.to_pylist(), key=lambda r: (order[r["family"]], r["index"]))
        keys = [(r["family"], r["index"]) for r in rows]
        if len(set(keys)) != len(keys):
            raise RuntimeError("a scene appears twice in the chunks")
        table = pa.Table.from_pylist(rows, schema=_schema(self.planner))
        buf = io.BytesIO()
        pq.write_table(table, buf)
        write_bytes_atomic(self.root / "results.parquet", buf.getvalue())
        out = io.BytesIO()
        pacsv.write_csv(table, out)
        write_bytes_atomic(self.root / "results.csv", out.getvalue())
        return table.num_rows

    @staticmethod
    def spec_of(root: str | Path) -> CampaignSpec:
        p = Path(root) / "spec.yaml"
        if not p.exists():
            raise InputError(str(root), None, "not a campaign results folder (no spec.yaml)")
        return spec_from_mapping(yaml.safe_load(p.read_text()), str(p))
