"""The results folder: the spec, one Parquet file per finished chunk, the final tables.

``RESULTS_DIR/spec.yaml`` is the campaign's spec; ``chunks/<family>--<start>.parquet``
each chunk's rows, written atomically (temp file and rename) as soon as the chunk is
done; ``results.parquet`` and ``results.csv`` the whole table, rebuilt from the chunks
(sorted by family order and index, one row per scene) when the campaign completes. A
restarted campaign runs only the chunks with no file; a chunk file is never half-written,
so nothing is lost and nothing is counted twice.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import yaml

from comcore.campaign.evaluate import COLUMNS
from comcore.campaign.spec import CampaignSpec, spec_from_mapping
from comcore.errors import InputError
from comcore.io.atomic import make_folder, write_bytes_atomic, write_text_atomic

__all__ = ["ResultStore"]


def _schema():  # type: ignore[no-untyped-def]
    import pyarrow as pa

    kinds = {"str": pa.string(), "int": pa.int64(), "float": pa.float64(), "bool": pa.bool_()}
    return pa.schema([(name, kinds[kind]) for name, kind in COLUMNS])


class ResultStore:
    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.chunk_dir = self.root / "chunks"

    def open(self, spec_doc: dict[str, Any]) -> None:
        """Start a campaign in this folder, or resume it; a folder of another campaign is refused."""
        spec_file = self.root / "spec.yaml"
        text = yaml.safe_dump(spec_doc, sort_keys=True)
        if spec_file.exists():
            if yaml.safe_load(spec_file.read_text()) != yaml.safe_load(text):
                raise InputError(str(self.root), "spec.yaml", "this folder holds another campaign's results")
        else:
            write_text_atomic(spec_file, text)
        make_folder(self.chunk_dir)

    def chunk_path(self, family: str, start: int) -> Path:
        return self.chunk_dir / f"{family}--{start:09d}.parquet"

    def done(self, family: str, start: int) -> bool:
        return self.chunk_path(family, start).exists()

    def write_chunk(self, family: str, start: int, rows: list[dict[str, Any]]) -> None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_pylist(rows, schema=_schema())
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
        table = pa.Table.from_pylist(rows, schema=_schema())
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
