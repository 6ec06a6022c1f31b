# Errors of the circuit loader and of the hexapod flags come to Python as exceptions with the C++ message.
import subprocess

import pytest

import ganglion

BAD_CIRCUIT = """format: ganglion-circuit/1
groups:
  - {name: out, model: paper_lif, size: 4}
connections:
  - {name: x, pre: nowhere, post: out, connectivity: all_to_all, weight: 0.5}
"""


def test_config_error_is_a_value_error():
    assert issubclass(ganglion.ConfigError, ValueError)
    assert issubclass(ganglion.UsageError, ValueError)


def test_rejected_circuit_file_raises_config_error_with_the_message_of_ganglion_run(tmp_path, ganglion_run):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_CIRCUIT)
    cli = subprocess.run([ganglion_run, str(path), "--ticks", "1", "--out", str(tmp_path / "out")],
                         capture_output=True, text=True)
    assert cli.returncode == 3
    with pytest.raises(ganglion.ConfigError) as error:
        ganglion.load(path)
    assert cli.stderr == f"ganglion-run: {error.value}\n"
    assert str(error.value).startswith(f"{path}:5:")


def test_unknown_parameter_override_names_the_override(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text("format: ganglion-circuit/1\ngroups:\n  - {name: out, model: paper_lif, size: 4}\n")
    with pytest.raises(ganglion.ConfigError, match="rate"):
        ganglion.load(path, overrides={"rate": 0.5})


def test_built_circuit_error_names_the_field():
    builder = ganglion.CircuitBuilder("bad")
    builder.group("out", "paper_lif", 4, params={"threshold": "high"})
    with pytest.raises(ganglion.ConfigError) as error:
        builder.build()
    assert str(error.value).endswith("<python>: field 'groups[0].params.threshold': expected a finite number, got 'high'")


def test_synapse_list_out_of_range_names_the_entry():
    builder = ganglion.CircuitBuilder("bad")
    builder.group("a", "paper_lif", 3).group("b", "paper_lif", 2)
    builder.connect("a->b", "a", "b", pre_index=[0, 1, 2], post_index=[0, 1, 5], weights=0.5)
    with pytest.raises(ganglion.ConfigError) as error:
        builder.build()
    assert "field 'connections[0].connectivity.list[2]" in str(error.value)


def test_bad_hexapod_flag_raises_usage_error_naming_the_flag():
    with pytest.raises(ganglion.UsageError) as error:
        ganglion.hexapod.learn(body="paper", ticks=-5)
    assert str(error.value) == ("--ticks: expected an integer in [1, 1099511627776], got '-5' "
                                "(see ganglion-hexapod learn --help)")


def test_a_flag_of_another_hexapod_command_raises_usage_error_naming_it():
    with pytest.raises(ganglion.UsageError) as error:
        ganglion.hexapod.learn(body="paper", seeds=3)
    assert str(error.value) == "unexpected arguments '--seeds' '3' (see ganglion-hexapod learn --help)"


def test_unknown_projection_is_a_config_error_listing_the_projections():
    net = ganglion.CircuitBuilder("x").group("a", "paper_lif", 2).connect(
        "a->a", "a", "a", connectivity="all_to_all", weight=0.1).build()
    with pytest.raises(ganglion.ConfigError, match=r"no projection 'b' \(it has a->a\)"):
        net.weights("b")
