"""Versioned formats (docs/formats.md, "Versions"): every JSON output of a real run, fabrication
and export matches its schema in docs/schemas/ (Debian's python3-jsonschema, draft 2020-12),
and readers refuse a newer major format_version or another format with exit code 2 and one
line, while they accept files without the keys and a newer minor."""
import copy
import json
import os
import shutil

import jsonschema
import pytest

import conftest

SCHEMAS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "schemas")
# Each format and where a run with --fabricate (and then `rotpatch export`) writes it.
OUTPUTS = {"report": "report.json", "layout": "layout.json", "patches": "patches.json",
           "config": "config.json", "parts": "fab/parts.json", "model": "fab/model.json",
           "schedule": "fab/schedule.json", "checks": "fab/checks.json"}


def cli(*args):
    """(exit code, stdout, stderr) of the CLI."""
    c = conftest.cli(*args)
    return c.returncode, c.stdout, c.stderr


def schema(name):
    with open(os.path.join(SCHEMAS, name + ".schema.json")) as f:
        return json.load(f)


def load(path):
    with open(path) as f:
        return json.load(f)


def save(path, data):
    with open(path, "w") as f:
        json.dump(data, f, indent=1)


def errors(name, data):
    return list(jsonschema.Draft202012Validator(schema(name)).iter_errors(data))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The canopy run as docs/user_guide.md makes it, small: DIR with DIR/fab re-exported."""
    d = tmp_path_factory.mktemp("formats")
    mesh, out = str(d / "canopy.obj"), str(d / "run")
    code, _, err = cli("example", "canopy", "--triangles", "1500", "--out", mesh)
    assert code == 0, err
    (d / "nopictures.toml").write_text("[pictures]\nenabled = false\n")
    code, _, err = cli("run", mesh, "--out", out, "--config", str(d / "nopictures.toml"),
                       "--fabricate", "--dxf", "--units", "m", "--edge-length", "1.0",
                       "--tolerance", "0", "-q")
    assert code == 0, err
    code, _, err = cli("export", out + "/fab", "--dxf", "-q")
    assert code == 0, err
    return out


def test_the_schemas_are_draft_2020_12_schemas():
    assert sorted(f for f in os.listdir(SCHEMAS)) == sorted(n + ".schema.json" for n in OUTPUTS)
    for name in OUTPUTS:
        jsonschema.Draft202012Validator.check_schema(schema(name))


@pytest.mark.parametrize("name", sorted(OUTPUTS))
def test_every_output_carries_its_format_and_matches_its_schema(run, name):
    data = load(os.path.join(run, OUTPUTS[name]))
    assert data["format"] == "rotpatch." + name
    assert data["format_version"] == "1.0"
    assert [e.message for e in errors(name, data)] == []


@pytest.mark.parametrize("name,key", [("report", "n_p"), ("layout", "patches"),
                                      ("patches", "patches"), ("config", "segmentation"),
                                      ("parts", "totals"), ("model", "members"),
                                      ("schedule", "totals"), ("checks", "failures"),
                                      ("parts", "format")])
def test_a_copy_without_a_required_key_fails_its_schema(run, name, key):
    data = load(os.path.join(run, OUTPUTS[name]))
    broken = copy.deepcopy(data)
    del broken[key]
    assert errors(name, data) == []
    assert any(f"'{key}' is a required property" in e.message for e in errors(name, broken))


def test_a_newer_major_or_another_format_fails_the_schema(run):
    data = load(os.path.join(run, OUTPUTS["parts"]))
    assert errors("parts", dict(data, format_version="2.0"))
    assert errors("parts", dict(data, format="rotpatch.patches"))
    assert errors("parts", dict(data, format_version="1.7")) == []  # a minor adds keys only


def set_version(path, version):
    data = load(path)
    data["format_version"] = version
    save(path, data)


def refused(code, err, file, version="2.0"):
    """Exit 2 and the one line naming the file and the problem."""
    assert code == 2, err
    assert err.strip().splitlines() == [
        f"rotpatch: {file}: format_version {version} is newer than this rotpatch reads (1.x)"]


def test_verify_and_export_refuse_parts_json_of_a_newer_major(run, tmp_path):
    fab = str(tmp_path / "fab")
    shutil.copytree(run + "/fab", fab)
    set_version(fab + "/parts.json", "2.0")
    refused(*cli("verify", fab)[::2], fab + "/parts.json")
    refused(*cli("export", fab, "--dxf")[::2], fab + "/parts.json")
    set_version(fab + "/parts.json", "1.0")
    set_version(fab + "/model.json", "3.1")
    refused(*cli("verify", fab)[::2], fab + "/model.json", "3.1")
    set_version(fab + "/model.json", "1.0")
    set_version(fab + "/checks.json", "2.0")
    refused(*cli("verify", fab)[::2], fab + "/checks.json")


def test_fabricate_refuses_patches_json_of_a_newer_major_or_another_format(run, tmp_path):
    rundir = str(tmp_path / "run")
    shutil.copytree(run, rundir, ignore=shutil.ignore_patterns("fab"))
    set_version(rundir + "/patches.json", "2.0")
    refused(*cli("fabricate", rundir, "--out", str(tmp_path / "fab"))[::2],
            rundir + "/patches.json")
    shutil.copy(run + "/fab/parts.json", rundir + "/patches.json")
    code, _, err = cli("fabricate", rundir, "--out", str(tmp_path / "fab"))
    assert code == 2, err
    assert err.strip().splitlines() == [
        f"rotpatch: {rundir}/patches.json: format is rotpatch.parts, expected rotpatch.patches"]
    assert not os.path.exists(tmp_path / "fab")


def test_run_config_and_report_refuse_a_newer_major(run, tmp_path):
    config = str(tmp_path / "config.json")
    shutil.copy(run + "/config.json", config)
    set_version(config, "2.0")
    refused(*cli("run", run + "/../canopy.obj", "--out", str(tmp_path / "out"),
                 "--config", config)[::2], config)
    rundir = str(tmp_path / "run")
    shutil.copytree(run, rundir, ignore=shutil.ignore_patterns("fab"))
    set_version(rundir + "/report.json", "2.0")
    refused(*cli("report", rundir)[::2], rundir + "/report.json")


def test_readers_accept_a_newer_minor_and_files_without_the_keys(run, tmp_path):
    fab = str(tmp_path / "fab")
    shutil.copytree(run + "/fab", fab)
    for f in ("parts.json", "model.json", "checks.json"):
        set_version(fab + "/" + f, "1.9")
    code, _, err = cli("verify", fab)
    assert code == 0, err
    for f in ("parts.json", "model.json", "checks.json"):
        data = load(fab + "/" + f)
        del data["format"], data["format_version"]
        save(fab + "/" + f, data)
    model = load(fab + "/model.json")  # model.json as written before format_version
    save(fab + "/model.json", dict(model, format="rotpatch-fabrication-model", version=1))
    code, _, err = cli("verify", fab)
    assert code == 0, err
    rundir = str(tmp_path / "run")
    shutil.copytree(run, rundir, ignore=shutil.ignore_patterns("fab"))
    set_version(rundir + "/patches.json", "1.4")
    code, _, err = cli("fabricate", rundir, "--out", str(tmp_path / "fab2"))
    assert code == 0, err


def test_the_module_refuses_a_newer_major_with_the_cli_message(run, tmp_path):
    import rotpatch
    fab = str(tmp_path / "fab")
    shutil.copytree(run + "/fab", fab)
    set_version(fab + "/parts.json", "2.0")
    with pytest.raises(Exception) as e:
        rotpatch.verify(fab)
    assert str(e.value) == (f"{fab}/parts.json: format_version 2.0 is newer than this rotpatch "
                            "reads (1.x)")
