"""CircuitBuilder: a circuit written in code, checked by the circuit loader like a file.

Each method adds one entry under the circuit file's key of the same name (docs/circuits.md) and returns
the builder; build() hands the whole description to the loader, so every error names the field it is in,
e.g. "<python>: field 'connections[1].connectivity.list[3]': ...".
"""

import numpy as np


class CircuitBuilder:
    def __init__(self, name="python", *, seed=None, max_delay=None, params=None, energy_profiles=None):
        self._description = {"format": "ganglion-circuit/1", "name": name,
                             "groups": [], "inputs": [], "connections": [], "modulators": [], "recorders": []}
        network = {}
        if seed is not None:
            network["seed"] = int(seed)
        if max_delay is not None:
            network["max_delay"] = int(max_delay)
        if network:
            self._description["network"] = network
        if params:
            self._description["params"] = dict(params)
        if energy_profiles is not None:
            self._description["energy"] = {"profiles": list(energy_profiles)}

    def group(self, name, model, size, params=None, **keys):
        """A neuron group: model (paper_lif, cuba_lif, loihi_lif, ...), size, its parameters."""
        entry = {"name": name, "model": model, "size": int(size), **keys}
        if params:
            entry["params"] = dict(params)
        self._description["groups"].append(entry)
        return self

    def input(self, name, generator, size=None, params=None, **keys):
        """An input generator (poisson, spike_times, ...) or a constant input (generator="constant")."""
        entry = {"name": name, "generator": generator, **keys}
        if size is not None:
            entry["size"] = int(size)
        if params:
            entry["params"] = dict(params)
        self._description["inputs"].append(entry)
        return self

    def connect(self, name, pre, post, *, connectivity=None, weight=None, delay=None, rule=None,
                pre_index=None, post_index=None, weights=None, delays=None, **keys):
        """A projection. Either a connectivity of the circuit format ({"all_to_all": True},
        {"fixed_probability": p, "seed": s}, {"matrix": [[...]]}) with weight and delay, or explicit synapses
        from arrays: pre_index, post_index (group-local), weights, and delays (default 1)."""
        entry = {"name": name, "pre": pre, "post": post, **keys}
        if pre_index is not None or post_index is not None or weights is not None:
            if connectivity is not None:
                raise ValueError(f"connection '{name}': give either connectivity or pre_index/post_index/weights")
            entry["connectivity"] = {"list": synapse_list(pre_index, post_index, weights, delays)}
        elif connectivity is not None:
            entry["connectivity"] = connectivity
        if weight is not None:
            entry["weight"] = weight
        if delay is not None:
            entry["delay"] = delay
        if rule is not None:
            entry["rule"] = rule
        self._description["connections"].append(entry)
        return self

    def modulator(self, name, **source):
        """A named modulator (reward, dopamine) and its source keys (constant, event, schedule)."""
        self._description["modulators"].append({"name": name, **source})
        return self

    def record_spikes(self, group, **keys):
        self._description["recorders"].append({"kind": "spikes", "group": group, **keys})
        return self

    def record_state(self, group, field, neurons=None, **keys):
        entry = {"kind": "state", "group": group, "field": field, **keys}
        if neurons is not None:
            entry["neurons"] = [int(n) for n in neurons]
        self._description["recorders"].append(entry)
        return self

    def record_weights(self, connection, every=1, **keys):
        self._description["recorders"].append({"kind": "weights", "connection": connection, "every": int(every), **keys})
        return self

    def description(self):
        """The circuit as a dict with the keys of a circuit file (empty lists left out)."""
        return {key: value for key, value in self._description.items() if value != []}

    def build(self, **options):
        """The Network (options as for ganglion.build: seed, plugins, threads, plastic)."""
        from ganglion import build
        return build(self.description(), name=options.pop("name", "<python>"), **options)


def synapse_list(pre_index, post_index, weights, delays=None):
    """[[pre, post, weight, delay], ...] from equal-length arrays; a scalar weight or delay is broadcast."""
    pre = np.asarray(pre_index, dtype=np.int64).ravel()
    post = np.asarray(post_index, dtype=np.int64).ravel()
    if pre.shape != post.shape:
        raise ValueError(f"pre_index has {pre.size} entries and post_index {post.size}")
    weight = np.broadcast_to(np.asarray(weights, dtype=np.float64), pre.shape)
    delay = np.broadcast_to(np.asarray(1 if delays is None else delays, dtype=np.int64), pre.shape)
    return [[int(a), int(b), float(w), int(d)] for a, b, w, d in zip(pre, post, weight, delay)]
