"""AIS on real recordings: NMEA with $PGHP timestamps, without timestamps, tag blocks, CSV variants."""

import csv
from datetime import UTC, datetime
from pathlib import Path

import pytest
import yaml

from comcore import load_scenario
from comcore.cli import main
from comcore.io.ais import read_reports
from comcore.io.ais_scenario import encounters, scenario_from_ais, select_reports

DATA = Path(__file__).resolve().parents[1] / "data" / "ais"
DMA = DATA / "dma-stream-example.nmea"
AEGEAN = DATA / "pyais-sample.nmea"


@pytest.fixture(scope="module")
def dma():
    return read_reports([DMA])


def test_dma_recording_decodes_with_timestamps(dma):
    reports, skipped = dma
    assert len(reports) > 2900 and len({r.mmsi for r in reports}) > 1350
    assert all(r.time is not None for r in reports)
    assert min(r.time for r in reports) >= datetime(2010, 6, 11, 11, 46, 0, tzinfo=UTC)
    assert max(r.time for r in reports) <= datetime(2010, 6, 11, 11, 46, 40, tzinfo=UTC)
    assert skipped.get("not position reports", 0) > 0


def test_recording_without_timestamps():
    reports, _ = read_reports([AEGEAN])
    assert reports and all(r.time is None for r in reports)
    sel = select_reports(reports, None)
    assert sel.at is None and sel.kept


def test_tag_block_timestamps(tmp_path):
    f = tmp_path / "tagged.nmea"
    f.write_text("\\s:test,c:1276256771*00\\!AIVDM,1,1,,A,13RlIW?04F1beOVEFLB9bRvH0L0L,0*6C\n")
    (r,), _ = read_reports([f])
    assert r.time == datetime.fromtimestamp(1276256771, tz=UTC)


SKAGEN = dict(origin=(57.675, 10.55), width=60, height=60, cell_size=100)


def test_scenario_from_the_dma_recording(dma):
    reports, _ = dma
    sc, sel = scenario_from_ais(reports, **SKAGEN)
    assert len(sc.vessels) >= 3
    assert (
        sel.dropped["outside the area"]
        and sel.dropped["not under way (at anchor, moored, aground, or SOG below 0.5 kn)"]
    )
    assert any("not available" in reason for reason in sel.dropped)
    for v in sc.vessels:
        assert v.id.isdigit() and len(v.id) == 9  # MMSIs
        assert {"lat", "lon", "sog_kn", "cog_deg", "time"} <= set(v.meta)
        course = v.meta["cog_deg"] if v.meta["course_from"] == "cog" else v.meta["heading_deg"]
        assert v.heading.value == round(course / 90) % 4


def test_latest_report_at_or_before_the_time(dma):
    reports, _ = dma
    at = datetime(2010, 6, 11, 11, 46, 20, tzinfo=UTC)
    sel = select_reports(reports, at)
    assert sel.at == at and all(r.time <= at for r in sel.kept)
    later = {r.mmsi for r in reports if r.time > at} - {r.mmsi for r in reports if r.time <= at}
    assert not later & {r.mmsi for r in sel.kept}


def write_csv(path, header, rows):
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)


def test_marinecadastre_csv_and_variants(tmp_path, dma):
    reports, _ = dma
    sc_nmea, _ = scenario_from_ais(reports, **SKAGEN)
    mc = tmp_path / "mc.csv"
    write_csv(
        mc,
        ["MMSI", "BaseDateTime", "LAT", "LON", "SOG", "COG", "Heading"],
        [[r.mmsi, r.time.strftime("%Y-%m-%dT%H:%M:%S.%f"), r.lat, r.lon, r.sog, r.cog, r.heading] for r in reports],
    )
    sc_csv, _ = scenario_from_ais(read_reports([mc])[0], **SKAGEN)
    assert [(v.id, v.start, v.goal, v.heading) for v in sc_csv.vessels] == [
        (v.id, v.start, v.goal, v.heading) for v in sc_nmea.vessels
    ]
    variant = tmp_path / "variant.csv"
    write_csv(
        variant,
        ["mmsi", "Timestamp", "Latitude", "Longitude", "SOG", "Heading"],
        [[r.mmsi, r.time.isoformat(), r.lat, r.lon, r.sog, r.heading] for r in reports],
    )
    sc_var, sel = scenario_from_ais(read_reports([variant])[0], **SKAGEN)
    assert sc_var.vessels and set(sel.course_from_heading) >= {v.id for v in sc_var.vessels}


def test_encounters_in_the_recording(dma):
    reports, _ = dma
    _, found = encounters(reports, None, dcpa_m=500, tcpa_s=1200)
    assert found
    for e in found:
        assert e.dcpa_m < 500 and 0 <= e.tcpa_s <= 1200 and e.dcpa_m <= e.range_m + 1e-6


def test_cli_ais_writes_a_scenario_that_solves(tmp_path, capsys):
    out = tmp_path / "skagen.yaml"
    assert main(["ais", str(DMA), "--origin", "57.675,10.55", "--size", "60,60", "--cell", "100", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "dropped" in text and "outside the area" in text
    sc = load_scenario(out)
    assert sc.origin == (57.675, 10.55) and sc.vessels
    assert yaml.safe_load(out.read_text())["vessels"][0]["meta"]["sog_kn"] > 0
    assert main(["solve", str(out), "-o", str(tmp_path / "s.json")]) == 0
    assert main(["ais", "--encounters", str(DMA)]) == 0
    assert "DCPA" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args",
    [
        ["--origin", "x,y", "--size", "5,5", "--cell", "10"],
        ["--origin", "57,10", "--size", "5", "--cell", "10"],
        ["--origin", "57,10", "--size", "5,5"],
        ["--at", "yesterday", "--encounters"],
        ["--origin", "57.675,10.55", "--size", "60,60", "--cell", "inf"],  # (a scenario no reader would take)
        ["--origin", "57.675,10.55", "--size", "60,60", "--cell", "nan"],
        ["--origin", "nan,10.55", "--size", "60,60", "--cell", "100"],
        ["--origin", "57.675,10.55", "--size", "60,60", "--cell", "100", "--horizon", "nan"],
        ["--origin", "57.675,10.55", "--size", "60,60", "--cell", "100", "--horizon", "-5"],
        ["--encounters", "--dcpa", "nan"],
        ["--encounters", "--dcpa", "-1"],
        ["--encounters", "--tcpa", "inf"],
    ],
)
def test_cli_ais_bad_options(tmp_path, capsys, args):
    assert main(["ais", str(DMA), *args, "-o", str(tmp_path / "x.yaml")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not (tmp_path / "x.yaml").exists()


@pytest.mark.parametrize(
    "content, said",
    [
        (bytes(range(256)) * 40, "not an AIS file: neither NMEA sentences (lines of !AIVDM…) nor a CSV of text"),
        (b"\x1b[2Jmmsi,\x07\n", "not an AIS file"),  # (no terminal control characters echoed)
        (",".join(f"c{i}" for i in range(500)).encode() + b"\n", "mmsi: no MMSI column (columns: c0, c1, "),
    ],
)
def test_cli_ais_a_file_that_is_not_ais_is_one_printable_line(tmp_path, capsys, content, said):
    f = tmp_path / "junk.nmea"
    f.write_bytes(content)
    out = tmp_path / "x.yaml"
    assert main(["ais", str(f), "--origin", "57,10", "--size", "5,5", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{f}: {said}" in err[0] and err[0].isprintable() and len(err[0]) < 400
    assert not out.exists()


def test_cli_ais_with_no_position_report_says_so_and_writes_nothing(tmp_path, capsys):
    f = tmp_path / "short.csv"
    f.write_text("mmsi,lat,lon\n1,2\n")  # a row too short to read
    for args in (
        ["--encounters"],
        ["--origin", "57,10", "--size", "5,5", "--cell", "10", "-o", str(tmp_path / "x.yaml")],
    ):
        assert main(["ais", str(f), *args]) == 1
        err = capsys.readouterr().err.strip().splitlines()
        assert err == [f"comcore: no position report in {f} (1 unreadable rows skipped)"]
    assert not (tmp_path / "x.yaml").exists()


def test_cli_ais_of_recordings_without_times_says_which_reports_it_took(tmp_path, capsys):
    """The Aegean sample carries no times: the scene is of each vessel's last report, said so (not "at None")."""
    out = tmp_path / "x.yaml"
    assert main(["ais", str(AEGEAN), "--origin", "1,1", "--size", "5,5", "--cell", "10", "-o", str(out)]) == 1
    said = capsys.readouterr()
    assert "at each vessel's last report (the recordings carry no times)" in said.out
    assert said.err.strip() == (
        "comcore: no vessel under way in the area at each vessel's last report (the recordings carry no times): "
        "nothing written"
    )
    assert "None" not in said.out + said.err and not out.exists()
