#include "kernels/nir/importer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <tuple>

#include "kernels/nir/recurrence.h"
#include "kernels/sources.h"

namespace ganglion::nir {
namespace {

using kernels::NirNeuron;

std::string shape_text(const Shape& shape) {
  std::string s = "[";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + "]";
}

enum class Role { kInput, kOutput, kGroup, kLinear };

struct FlatNode {
  std::string name;       // flat name
  const Node* node = nullptr;
  std::string type;       // NIR type; "Port" for a nested graph's Input/Output
  Role role = Role::kLinear;
  std::optional<Shape> in, out;
  GroupId group = 0;      // kInput, kGroup
  bool spiking = false;   // kInput, kGroup
};

struct FlatEdge {
  std::size_t from, to;
  std::string where;  // HDF5 path of the edges dataset and the index
};

struct SparseMap {
  std::uint64_t in_size = 0, out_size = 0;
  std::vector<MapEntry> entries;
};

class Importer {
 public:
  Importer(const NirFile& file, const ImportOptions& options) : file_(file), options_(options) {}

  // into == nullptr: a network of its own; else the groups go into `into`, named prefix + "/" + node.
  ImportedGraph run(runtime::NetworkBuilder* into, const std::string& prefix) {
    if (!std::isfinite(options_.dt) || options_.dt <= 0.0) {
      throw ConfigError(file_.file, "dt", "the time step must be given, finite and > 0 (NIR files carry none)");
    }
    flatten(file_.graph, "", true);
    infer_shapes();
    return build(into, prefix);
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ConfigError(file_.file + ": HDF5 path '" + path + "': " + what);
  }

  // ---- flattening ---------------------------------------------------------------------------------
  struct Ports {
    std::optional<std::size_t> entry, exit;
  };

  Ports flatten(const Graph& graph, const std::string& prefix, bool top) {
    std::map<std::string, Ports> nested;
    std::map<std::string, std::size_t> index;
    Ports ports;
    for (const Node& node : graph.nodes) {
      if (node.type == "NIRGraph") {
        nested[node.name] = flatten(*node.graph, prefix + node.name + "/", false);
        continue;
      }
      FlatNode f;
      f.name = prefix + node.name;
      f.node = &node;
      f.type = node.type;
      if (node.type == "Input" || node.type == "Output") {
        if (top) {
          f.role = node.type == "Input" ? Role::kInput : Role::kOutput;
        } else {
          f.type = "Port";
          f.role = Role::kLinear;
          Ports& p = ports;
          auto& slot = node.type == "Input" ? p.entry : p.exit;
          if (slot) fail(node.path, "a nested NIRGraph with more than one " + node.type +
                                        " node; ports of nested graphs are not defined by NIR (its `G.B` syntax is unimplemented)");
          slot = nodes_.size();
        }
      } else if (node.type == "IF" || node.type == "LIF" || node.type == "CubaLIF" || node.type == "Threshold" ||
                 node.type == "I" || node.type == "LI" || node.type == "CubaLI") {
        f.role = Role::kGroup;
        f.spiking = node.type == "IF" || node.type == "LIF" || node.type == "CubaLIF" || node.type == "Threshold";
      }
      index[node.name] = nodes_.size();
      nodes_.push_back(std::move(f));
      if (nodes_.size() > options_.limits.max_nodes) {
        fail(node.path, "the graph has more than " + std::to_string(options_.limits.max_nodes) + " nodes");
      }
    }
    const std::string edges_path = graph.path + "/edges";
    for (std::size_t e = 0; e < graph.edges.size(); ++e) {
      const std::string& source = graph.edges[e].first;
      const std::string& target = graph.edges[e].second;
      const std::string where = edges_path + "[" + std::to_string(e) + "] ('" + source + "' -> '" + target + "')";
      auto resolve = [&](const std::string& name, bool as_source) -> std::size_t {
        if (auto it = nested.find(name); it != nested.end()) {
          const auto& port = as_source ? it->second.exit : it->second.entry;
          if (!port) {
            fail(edges_path, "edge " + std::to_string(e) + " ('" + source + "' -> '" + target + "'): the nested graph '" +
                                 name + "' has no " + (as_source ? "Output" : "Input") + " node to connect");
          }
          return *port;
        }
        return index.at(name);
      };
      const std::size_t from = resolve(source, true);
      if (nodes_[from].role == Role::kOutput) fail(where, "an edge out of the Output node '" + nodes_[from].name + "'");
      edges_.push_back({from, resolve(target, false), where});
    }
    return ports;
  }

  // ---- shapes -------------------------------------------------------------------------------------
  static std::uint64_t elements(const Shape& s) {
    std::uint64_t n = 1;
    for (auto e : s) n *= static_cast<std::uint64_t>(e);
    return n;
  }

  Shape integer_shape(const Tensor& t, const std::string& what) const {
    if (t.shape.size() > 1) fail(t.path, "expected a 1-D list of " + what);
    Shape s;
    for (double v : t.values) {
      if (v < 0 || v > (1 << 30)) fail(t.path, what + " " + std::to_string(static_cast<long long>(v)) + " is out of range [0, 2^30]");
      s.push_back(static_cast<std::int64_t>(v));
    }
    return s;
  }

  // A parameter's element count must fit the neuron limit; its shape is the node's shape unless 0-d.
  std::optional<Shape> parameter_shape(const FlatNode& f) const {
    std::optional<Shape> shape;
    std::string first;
    for (const auto& [name, t] : f.node->fields) {
      if (t.shape.empty()) continue;
      if (!shape) {
        shape = t.shape;
        first = name;
      } else if (*shape != t.shape) {
        fail(t.path, "has shape " + shape_text(t.shape) + " but '" + first + "' has " + shape_text(*shape) +
                         "; a node's parameters share one shape");
      }
    }
    if (shape) {
      for (auto e : *shape) {
        if (e <= 0) fail(f.node->path, "parameters of shape " + shape_text(*shape) + "; every extent must be >= 1");
      }
    }
    return shape;
  }

  struct ConvGeometry {
    std::size_t dims = 2;
    std::int64_t c_out = 0, c_in = 0, groups = 1;
    std::int64_t kernel[2]{1, 1}, stride[2]{1, 1}, dilation[2]{1, 1}, pad_before[2]{0, 0}, pad_total[2]{0, 0};
    std::int64_t in[2]{1, 1}, out[2]{1, 1};
  };

  std::vector<std::int64_t> pair_field(const FlatNode& f, const char* name, std::size_t dims, std::int64_t min) const {
    const Tensor* t = f.node->field(name);
    if (t->values.size() != 1 && t->values.size() != dims) {
      fail(t->path, "has " + std::to_string(t->values.size()) + " values; expected " + std::to_string(dims));
    }
    std::vector<std::int64_t> out(dims);
    for (std::size_t k = 0; k < dims; ++k) {
      const double v = t->values[t->values.size() == 1 ? 0 : k];
      if (v < static_cast<double>(min) || v > 65536) {
        fail(t->path, "value " + std::to_string(static_cast<long long>(v)) + " is out of range [" + std::to_string(min) +
                          ", 65536]");
      }
      out[k] = static_cast<std::int64_t>(v);
    }
    return out;
  }

  ConvGeometry conv_geometry(const FlatNode& f, const Shape& in) const {
    ConvGeometry g;
    const bool pool = f.type == "SumPool2d" || f.type == "AvgPool2d";
    g.dims = f.type == "Conv1d" ? 1 : 2;
    if (in.size() != g.dims + 1) {
      fail(f.node->path, f.type + " takes (channels, " + std::string(g.dims == 1 ? "length" : "height, width") +
                             "), got the shape " + shape_text(in));
    }
    std::vector<std::int64_t> kernel, stride, dilation(g.dims, 1), padding(g.dims, 0);
    if (pool) {
      kernel = pair_field(f, "kernel_size", g.dims, 1);
      stride = pair_field(f, "stride", g.dims, 1);
      padding = pair_field(f, "padding", g.dims, 0);
      g.c_in = g.c_out = in[0];
    } else {
      const Tensor* w = f.node->field("weight");
      if (w->shape.size() != g.dims + 2) {
        fail(w->path, "has shape " + shape_text(w->shape) + "; expected (C_out, C_in/groups, " +
                          std::string(g.dims == 1 ? "K)" : "kH, kW)"));
      }
      g.groups = pair_field(f, "groups", 1, 1)[0];
      g.c_out = w->shape[0];
      g.c_in = w->shape[1] * g.groups;
      if (g.c_out % g.groups != 0) fail(w->path, "C_out " + std::to_string(g.c_out) + " is not a multiple of groups");
      if (in[0] != g.c_in) {
        fail(f.node->path, "takes " + std::to_string(g.c_in) + " channels (weight and groups) but its input has shape " +
                               shape_text(in));
      }
      for (std::size_t k = 0; k < g.dims; ++k) kernel.push_back(w->shape[2 + k]);
      stride = pair_field(f, "stride", g.dims, 1);
      dilation = pair_field(f, "dilation", g.dims, 1);
      if (f.node->padding_mode.empty()) padding = pair_field(f, "padding", g.dims, 0);
      if (f.node->padding_mode == "same" && std::any_of(stride.begin(), stride.end(), [](std::int64_t s) { return s != 1; })) {
        fail(f.node->path, "padding 'same' with a stride other than 1 (PyTorch rejects it too)");
      }
      const Tensor* b = f.node->field("bias");
      if (b->values.size() != static_cast<std::size_t>(g.c_out)) {
        fail(b->path, "has " + std::to_string(b->values.size()) + " values; expected C_out = " + std::to_string(g.c_out));
      }
    }
    for (std::size_t k = 0; k < g.dims; ++k) {
      g.kernel[k] = kernel[k];
      g.stride[k] = stride[k];
      g.dilation[k] = dilation[k];
      g.in[k] = in[1 + k];
      const std::int64_t span = g.dilation[k] * (g.kernel[k] - 1);
      if (f.node->padding_mode == "same") {
        // PyTorch's padding='same': total d(k−1), the extra one on the far side.
        g.pad_total[k] = span;
        g.pad_before[k] = span / 2;
      } else {
        g.pad_before[k] = padding[k];
        g.pad_total[k] = 2 * padding[k];
      }
      const std::int64_t room = g.in[k] + g.pad_total[k] - span - 1;
      if (room < 0) fail(f.node->path, "the kernel is larger than the padded input " + shape_text(in));
      g.out[k] = f.node->padding_mode == "same" ? g.in[k] : room / g.stride[k] + 1;
    }
    return g;
  }

  // The output shape of node f for input shape `in`; checks what the parameters require of `in`.
  Shape output_shape(const FlatNode& f, const Shape& in) const {
    const std::string& t = f.type;
    if (t == "Affine" || t == "Linear") {
      const Tensor* w = f.node->field("weight");
      return {w->shape[0]};
    }
    if (t == "Conv1d" || t == "Conv2d" || t == "SumPool2d" || t == "AvgPool2d") {
      const ConvGeometry g = conv_geometry(f, in);
      Shape out{g.c_out};
      for (std::size_t k = 0; k < g.dims; ++k) out.push_back(g.out[k]);
      return out;
    }
    if (t == "Flatten") {
      const auto n = static_cast<std::int64_t>(in.size());
      auto dim = [&](const char* name, std::int64_t fallback) {
        const Tensor* d = f.node->field(name);
        if (d != nullptr && d->values.size() != 1) fail(d->path, "expected one integer");
        std::int64_t v = d ? static_cast<std::int64_t>(d->values[0]) : fallback;
        if (v < 0) v += n;
        if (v < 0 || v >= std::max<std::int64_t>(n, 1)) {
          fail(d ? d->path : f.node->path, std::string(name) + " is out of range for the input shape " + shape_text(in));
        }
        return v;
      };
      const std::int64_t start = dim("start_dim", 1), end = dim("end_dim", -1);
      if (in.empty()) return in;
      if (start > end) fail(f.node->path, "start_dim is after end_dim for the input shape " + shape_text(in));
      Shape out(in.begin(), in.begin() + start);
      out.push_back(std::accumulate(in.begin() + start, in.begin() + end + 1, std::int64_t{1}, std::multiplies<>()));
      out.insert(out.end(), in.begin() + end + 1, in.end());
      return out;
    }
    return in;
  }

  // The input shape node f states itself, if any.
  std::optional<Shape> intrinsic_input(const FlatNode& f) const {
    const std::string& t = f.type;
    if (t == "Input" || t == "Output" || t == "Port") {
      Shape s = integer_shape(*f.node->field("shape"), "extents");
      for (auto e : s) {
        if (e <= 0) fail(f.node->field("shape")->path, "extent " + std::to_string(e) + "; every extent must be >= 1");
      }
      return s;
    }
    if (t == "Affine" || t == "Linear") {
      const Tensor* w = f.node->field("weight");
      if (w->shape.size() != 2) {
        fail(w->path, "has shape " + shape_text(w->shape) + "; expected (out, in) (batched weights are not supported)");
      }
      if (w->shape[0] <= 0 || w->shape[1] <= 0) fail(w->path, "is empty");
      if (t == "Affine") {
        const Tensor* b = f.node->field("bias");
        if (b->values.size() != static_cast<std::size_t>(w->shape[0])) {
          fail(b->path, "has " + std::to_string(b->values.size()) + " values; expected " + std::to_string(w->shape[0]) +
                            " (the weight's rows)");
        }
      }
      return Shape{w->shape[1]};
    }
    if (t == "Conv1d" || t == "Conv2d") {
      const Tensor* w = f.node->field("weight");
      const std::size_t dims = t == "Conv1d" ? 1 : 2;
      if (w->shape.size() != dims + 2) fail(w->path, "has shape " + shape_text(w->shape) + "; expected " + std::to_string(dims + 2) + " dimensions");
      const Tensor* in = f.node->field("input_shape");
      if (in == nullptr) return std::nullopt;
      Shape spatial = integer_shape(*in, "extents");
      if (spatial.size() != dims) fail(in->path, "has " + std::to_string(spatial.size()) + " extents; expected " + std::to_string(dims));
      const std::int64_t groups = pair_field(f, "groups", 1, 1)[0];
      Shape s{w->shape[1] * groups};
      s.insert(s.end(), spatial.begin(), spatial.end());
      return s;
    }
    if (t == "Flatten") {
      if (const Tensor* in = f.node->field("input_type")) return integer_shape(*in, "extents");
      return std::nullopt;
    }
    if (t == "SumPool2d" || t == "AvgPool2d") return std::nullopt;
    return parameter_shape(f);  // neurons, Scale, Threshold, Delay
  }

  void set_input(std::size_t v, const Shape& in) {
    FlatNode& f = nodes_[v];
    if (elements(in) > options_.limits.max_neurons) {
      fail(f.node->path, "shape " + shape_text(in) + " has more than " + std::to_string(options_.limits.max_neurons) + " elements");
    }
    f.in = in;
    f.out = output_shape(f, in);
    if (elements(*f.out) > options_.limits.max_neurons) {
      fail(f.node->path, "output shape " + shape_text(*f.out) + " has more than " + std::to_string(options_.limits.max_neurons) + " elements");
    }
  }

  void infer_shapes() {
    for (std::size_t v = 0; v < nodes_.size(); ++v) {
      if (auto in = intrinsic_input(nodes_[v])) set_input(v, *in);
    }
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& e : edges_) {
        if (nodes_[e.from].out && !nodes_[e.to].in) {
          set_input(e.to, *nodes_[e.from].out);
          changed = true;
        }
      }
    }
    for (const auto& e : edges_) {
      const FlatNode& a = nodes_[e.from];
      const FlatNode& b = nodes_[e.to];
      if (a.out && b.in && *a.out != *b.in) {
        fail(e.where, "shape mismatch: '" + a.name + "' outputs " + shape_text(*a.out) + " but '" + b.name + "' takes " +
                          shape_text(*b.in));
      }
    }
    for (const auto& f : nodes_) {
      if (!f.in) fail(f.node->path, "cannot infer the shape of '" + f.name + "': no parameter, field or incoming edge gives it");
    }
  }

  // ---- linear maps --------------------------------------------------------------------------------
  void check_entries(std::uint64_t count, const std::string& path) const {
    if (count > options_.limits.max_synapses) {
      fail(path, "would connect " + std::to_string(count) + " synapses, more than the limit of " +
                     std::to_string(options_.limits.max_synapses));
    }
  }

  static double broadcast(const Tensor& t, std::size_t k) { return t.values.size() == 1 ? t.values[0] : t.values[k]; }

  SparseMap node_map(const FlatNode& f) const {
    SparseMap m;
    m.in_size = elements(*f.in);
    m.out_size = elements(*f.out);
    const std::string& t = f.type;
    if (t == "Affine" || t == "Linear") {
      const Tensor* w = f.node->field("weight");
      check_entries(w->values.size(), w->path);
      const auto rows = static_cast<std::uint32_t>(w->shape[0]), cols = static_cast<std::uint32_t>(w->shape[1]);
      m.entries.reserve(w->values.size());
      for (std::uint32_t o = 0; o < rows; ++o) {
        for (std::uint32_t i = 0; i < cols; ++i) m.entries.push_back({o, i, 0, w->values[std::size_t{o} * cols + i]});
      }
    } else if (t == "Conv1d" || t == "Conv2d" || t == "SumPool2d" || t == "AvgPool2d") {
      conv_map(f, m);
    } else {
      const Tensor* scale = t == "Scale" ? f.node->field("scale") : nullptr;
      const Tensor* delay = t == "Delay" ? f.node->field("delay") : nullptr;
      m.entries.reserve(m.in_size);
      for (std::uint32_t k = 0; k < m.in_size; ++k) {
        MapEntry e{k, k, 0, scale ? broadcast(*scale, k) : 1.0};
        if (delay) e.delay = delay_ticks(*delay, k);
        m.entries.push_back(e);
      }
    }
    return m;
  }

  std::uint32_t delay_ticks(const Tensor& delay, std::size_t k) const {
    const double seconds = broadcast(delay, k);
    const double ticks = seconds / options_.dt;
    const double whole = std::round(ticks);
    if (seconds < 0 || std::fabs(ticks - whole) > 1e-6 * std::max(1.0, std::fabs(ticks)) || whole > options_.limits.max_delay) {
      fail(delay.path, "element " + std::to_string(k) + ": a delay of " + std::to_string(seconds) + " is " +
                           std::to_string(ticks) + " steps of dt; expected a whole number of steps in [0, " +
                           std::to_string(options_.limits.max_delay) + "]");
    }
    return static_cast<std::uint32_t>(whole);
  }

  void conv_map(const FlatNode& f, SparseMap& m) const {
    const ConvGeometry g = conv_geometry(f, *f.in);
    const bool pool = f.type == "SumPool2d" || f.type == "AvgPool2d";
    const Tensor* w = pool ? nullptr : f.node->field("weight");
    const double average = f.type == "AvgPool2d" ? 1.0 / static_cast<double>(g.kernel[0] * g.kernel[1]) : 1.0;
    const std::int64_t in_per_group = g.c_in / g.groups, out_per_group = g.c_out / g.groups;
    const std::uint64_t bound = static_cast<std::uint64_t>(g.c_out) * g.out[0] * g.out[1] *
                                static_cast<std::uint64_t>(pool ? 1 : in_per_group) * g.kernel[0] * g.kernel[1];
    check_entries(bound, f.node->path);
    m.entries.reserve(bound);
    for (std::int64_t co = 0; co < g.c_out; ++co) {
      const std::int64_t group = pool ? 0 : co / out_per_group;
      for (std::int64_t oy = 0; oy < g.out[0]; ++oy) {
        for (std::int64_t ox = 0; ox < g.out[1]; ++ox) {
          const auto out = static_cast<std::uint32_t>((co * g.out[0] + oy) * g.out[1] + ox);
          const std::int64_t c_first = pool ? co : group * in_per_group;
          const std::int64_t c_count = pool ? 1 : in_per_group;
          for (std::int64_t c = 0; c < c_count; ++c) {
            const std::int64_t ci = c_first + c;
            for (std::int64_t ky = 0; ky < g.kernel[0]; ++ky) {
              const std::int64_t iy = oy * g.stride[0] - g.pad_before[0] + ky * g.dilation[0];
              if (iy < 0 || iy >= g.in[0]) continue;
              for (std::int64_t kx = 0; kx < g.kernel[1]; ++kx) {
                const std::int64_t ix = ox * g.stride[1] - g.pad_before[1] + kx * g.dilation[1];
                if (ix < 0 || ix >= g.in[1]) continue;
                const auto in = static_cast<std::uint32_t>((ci * g.in[0] + iy) * g.in[1] + ix);
                const double weight =
                    pool ? average : w->values[static_cast<std::size_t>(((co * in_per_group + c) * g.kernel[0] + ky) * g.kernel[1] + kx)];
                m.entries.push_back({out, in, 0, weight});
              }
            }
          }
        }
      }
    }
  }

  std::vector<double> node_bias(const FlatNode& f) const {
    if (f.type == "Affine") return f.node->field("bias")->values;
    if (f.type != "Conv1d" && f.type != "Conv2d") return {};
    const Tensor* b = f.node->field("bias");
    if (std::all_of(b->values.begin(), b->values.end(), [](double v) { return v == 0.0; })) return {};
    std::vector<double> out(elements(*f.out));
    const std::size_t per_channel = out.size() / b->values.size();
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = b->values[k / per_channel];
    return out;
  }

  // b ∘ a: first a, then b. Merges entries that connect the same (out, in, delay).
  SparseMap compose(const SparseMap& b, const SparseMap& a, const std::string& path) const {
    std::vector<std::uint32_t> begin(a.out_size + 1, 0);
    for (const auto& e : a.entries) ++begin[e.out + 1];
    for (std::size_t k = 0; k < a.out_size; ++k) begin[k + 1] += begin[k];
    std::vector<std::uint32_t> order(a.entries.size());
    {
      std::vector<std::uint32_t> next(begin.begin(), begin.end() - 1);
      for (std::uint32_t k = 0; k < a.entries.size(); ++k) order[next[a.entries[k].out]++] = k;
    }
    std::uint64_t count = 0;
    for (const auto& e : b.entries) count += begin[e.in + 1] - begin[e.in];
    check_entries(count, path);
    SparseMap c;
    c.in_size = a.in_size;
    c.out_size = b.out_size;
    c.entries.reserve(count);
    for (const auto& eb : b.entries) {
      for (std::uint32_t k = begin[eb.in]; k < begin[eb.in + 1]; ++k) {
        const MapEntry& ea = a.entries[order[k]];
        c.entries.push_back({eb.out, ea.in, ea.delay + eb.delay, eb.weight * ea.weight});
      }
    }
    merge(c.entries);
    return c;
  }

  static void merge(std::vector<MapEntry>& entries) {
    std::sort(entries.begin(), entries.end(), [](const MapEntry& x, const MapEntry& y) {
      return std::tie(x.out, x.in, x.delay) < std::tie(y.out, y.in, y.delay);
    });
    std::size_t w = 0;
    for (std::size_t r = 0; r < entries.size(); ++r) {
      if (w > 0 && entries[w - 1].out == entries[r].out && entries[w - 1].in == entries[r].in &&
          entries[w - 1].delay == entries[r].delay) {
        entries[w - 1].weight += entries[r].weight;
      } else {
        entries[w++] = entries[r];
      }
    }
    entries.resize(w);
  }

  static SparseMap identity(std::uint64_t n) {
    SparseMap m;
    m.in_size = m.out_size = n;
    m.entries.reserve(n);
    for (std::uint32_t k = 0; k < n; ++k) m.entries.push_back({k, k, 0, 1.0});
    return m;
  }

  // Walks the linear nodes after `from`, calling reach(terminal, map from `from`'s output, edge).
  void walk(std::size_t from, const SparseMap& map, std::vector<char>& on_path,
            const std::function<void(std::size_t, const SparseMap&, const FlatEdge&)>& reach) {
    for (const auto& e : edges_) {
      if (e.from != from) continue;
      const FlatNode& v = nodes_[e.to];
      if (v.role != Role::kLinear) {
        reach(e.to, map, e);
        continue;
      }
      if (on_path[e.to]) fail(e.where, "a cycle through '" + v.name + "' without a neuron node on it");
      if (++compositions_ > options_.limits.max_nodes * 16) {
        fail(e.where, "the linear nodes between neuron groups form more than " + std::to_string(options_.limits.max_nodes * 16) +
                          " routes; ganglion composes each route into synapses");
      }
      on_path[e.to] = 1;
      const SparseMap composed = compose(node_map(v), map, v.node->path);
      walk(e.to, composed, on_path, reach);
      on_path[e.to] = 0;
    }
  }

  // ---- building -----------------------------------------------------------------------------------
  NirNeuron::Params neuron_params(const FlatNode& f) const {
    NirNeuron::Params p;
    const std::string& t = f.type;
    p.kind = t == "I" ? NirNeuron::Kind::kI
             : t == "IF" ? NirNeuron::Kind::kIF
             : t == "LI" ? NirNeuron::Kind::kLI
             : t == "LIF" ? NirNeuron::Kind::kLIF
             : t == "CubaLI" ? NirNeuron::Kind::kCubaLI
             : t == "CubaLIF" ? NirNeuron::Kind::kCubaLIF
                              : NirNeuron::Kind::kThreshold;
    p.dt = options_.dt;
    p.reset = options_.reset;
    p.current = options_.current;
    p.integration = options_.integration;
    const std::uint64_t n = elements(*f.in);
    auto take = [&](const char* field, std::vector<double>& out, std::optional<double> fallback, bool positive) {
      const Tensor* tensor = f.node->field(field);
      out.assign(n, fallback.value_or(0.0));
      if (tensor == nullptr) return;
      if (tensor->values.size() != 1 && tensor->values.size() != n) {
        fail(tensor->path, "has " + std::to_string(tensor->values.size()) + " values; expected " + std::to_string(n));
      }
      for (std::size_t k = 0; k < n; ++k) {
        out[k] = broadcast(*tensor, k);
        if (positive && !(out[k] > 0.0)) {
          fail(tensor->path, "element " + std::to_string(k) + " is " + std::to_string(out[k]) + "; a time constant must be > 0");
        }
      }
    };
    const bool spiking = f.spiking && t != "Threshold";
    if (t == "Threshold") take("threshold", p.v_threshold, std::nullopt, false);
    if (t != "Threshold") take("r", p.r, std::nullopt, false);
    if (t == "LI" || t == "LIF") take("tau", p.tau_mem, std::nullopt, true);
    if (t == "CubaLI" || t == "CubaLIF") {
      take("tau_mem", p.tau_mem, std::nullopt, true);
      take("tau_syn", p.tau_syn, std::nullopt, true);
      take("w_in", p.w_in, 1.0, false);
    }
    if (t == "LI" || t == "LIF" || t == "CubaLI" || t == "CubaLIF") take("v_leak", p.v_leak, std::nullopt, false);
    if (spiking) {
      take("v_threshold", p.v_threshold, std::nullopt, false);
      take("v_reset", p.v_reset, 0.0, false);
    }
    return p;
  }

  ImportedGraph build(runtime::NetworkBuilder* into, const std::string& prefix) {
    ImportedGraph out;
    out.version = file_.version;
    // Groups, in node order.
    std::vector<std::size_t> group_nodes;
    std::uint64_t neurons = 0;
    for (std::size_t v = 0; v < nodes_.size(); ++v) {
      FlatNode& f = nodes_[v];
      if (f.role != Role::kInput && f.role != Role::kGroup) continue;
      neurons += elements(*f.in);
      if (neurons > options_.limits.max_neurons) {
        fail(f.node->path, "the graph has more than " + std::to_string(options_.limits.max_neurons) + " neurons");
      }
      f.group = static_cast<GroupId>(group_nodes.size());
      if (f.role == Role::kInput) f.spiking = true;
      group_nodes.push_back(v);
    }
    // Connections between groups, output sources and biases.
    struct Link {
      std::size_t from, to;
      std::vector<MapEntry> entries;
      std::string where;
    };
    std::map<std::pair<std::size_t, std::size_t>, Link> links;
    std::map<std::size_t, std::vector<OutputSource>> output_sources;
    std::map<std::size_t, std::vector<double>> constant;  // terminal node → constant input per element
    std::vector<char> on_path(nodes_.size(), 0);
    std::uint64_t synapses = 0;
    for (std::size_t s : group_nodes) {
      const FlatNode& source = nodes_[s];
      walk(s, identity(elements(*source.out)), on_path, [&](std::size_t t, const SparseMap& map, const FlatEdge& edge) {
        const FlatNode& target = nodes_[t];
        if (target.role == Role::kOutput) {
          output_sources[t].push_back({source.group, source.spiking, 0, map.entries});
          return;
        }
        if (target.role == Role::kInput) fail(edge.where, "an edge into the Input node '" + target.name + "'");
        if (!source.spiking) {
          fail(edge.where, "'" + source.name + "' (" + source.type + ") outputs its state v, a real value that ganglion's "
                           "spikes cannot carry to '" + target.name + "'; only an Output may follow a non-spiking node");
        }
        synapses += map.entries.size();
        check_entries(synapses, edge.where);
        Link& link = links[{s, t}];
        link.from = s;
        link.to = t;
        if (link.where.empty()) link.where = edge.where;
        link.entries.insert(link.entries.end(), map.entries.begin(), map.entries.end());
      });
    }
    for (std::size_t v = 0; v < nodes_.size(); ++v) {
      const FlatNode& f = nodes_[v];
      if (f.role != Role::kLinear) continue;
      const std::vector<double> bias = node_bias(f);
      if (bias.empty()) continue;
      walk(v, identity(bias.size()), on_path, [&](std::size_t t, const SparseMap& map, const FlatEdge& edge) {
        if (nodes_[t].role == Role::kInput) fail(edge.where, "an edge into the Input node '" + nodes_[t].name + "'");
        auto& c = constant[t];
        c.resize(elements(*nodes_[t].in), 0.0);
        for (const auto& e : map.entries) c[e.out] += e.weight * bias[e.in];
      });
    }
    // Recurrent edges: group links back to a group on the current path from the inputs (NIRTorch).
    // Groups are numbered in node order, which is name order within each graph.
    std::vector<std::vector<std::size_t>> successors(group_nodes.size());
    std::vector<bool> is_input(group_nodes.size());
    for (std::size_t g = 0; g < group_nodes.size(); ++g) is_input[g] = nodes_[group_nodes[g]].role == Role::kInput;
    for (auto& [key, link] : links) {
      merge(link.entries);
      successors[nodes_[key.first].group].push_back(nodes_[key.second].group);
    }
    for (const auto& [from, to] : recurrent_links(is_input, successors)) recurrent_.insert({group_nodes[from], group_nodes[to]});
    // Depth: the longest chain of forward links from the inputs (forward links form a DAG).
    // Post-order over the forward links (an explicit stack: chains can be long).
    std::vector<std::size_t> order;
    {
      std::vector<char> seen(group_nodes.size(), 0);
      std::vector<std::pair<std::size_t, std::size_t>> stack;
      for (std::size_t root = 0; root < group_nodes.size(); ++root) {
        if (seen[root]) continue;
        seen[root] = 1;
        stack.push_back({root, 0});
        while (!stack.empty()) {
          auto& [g, next] = stack.back();
          if (next == successors[g].size()) {
            order.push_back(g);
            stack.pop_back();
            continue;
          }
          const std::size_t w = successors[g][next++];
          if (!seen[w] && !recurrent_.count({group_nodes[g], group_nodes[w]})) {
            seen[w] = 1;
            stack.push_back({w, 0});
          }
        }
      }
    }
    std::vector<std::int64_t> depth(nodes_.size(), 0);
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const std::size_t v = group_nodes[*it];
      for (std::size_t w : successors[*it]) {
        if (!recurrent_.count({v, group_nodes[w]})) depth[group_nodes[w]] = std::max(depth[group_nodes[w]], depth[v] + 1);
      }
    }
    // The network.
    std::uint32_t max_delay = 1;
    for (auto& [key, link] : links) {
      const std::int64_t base = depth[key.second] - depth[key.first] + (recurrent_.count(key) ? 1 : 0);
      for (auto& e : link.entries) {
        const std::int64_t d = base + e.delay;
        if (d < 1) {
          fail(link.where, "a recurrence from '" + nodes_[key.first].name + "' back to '" + nodes_[key.second].name +
                               "' spans " + std::to_string(2 - base) + " neuron layers: ganglion's pipeline needs a Delay of at least " +
                               std::to_string(1 - base) + " step(s) on it (a recurrence into the same layer needs none)");
        }
        if (d > options_.limits.max_delay) {
          fail(link.where, "needs a synaptic delay of " + std::to_string(d) + " ticks, more than the limit of " +
                               std::to_string(options_.limits.max_delay));
        }
        e.delay = static_cast<std::uint32_t>(d);
        max_delay = std::max<std::uint32_t>(max_delay, e.delay);
      }
    }
    std::optional<runtime::NetworkBuilder> own;
    if (into == nullptr) {
      runtime::NetworkConfig config;
      config.max_delay = max_delay;
      config.limits = options_.core_limits;
      config.seed = options_.seed;
      config.max_synapses = options_.limits.max_synapses;
      into = &own.emplace(config);
    } else if (max_delay > into->config().max_delay) {
      fail("/node", "the graph needs synaptic delays of up to " + std::to_string(max_delay) +
                        " ticks, more than the network's max_delay of " + std::to_string(into->config().max_delay));
    }
    runtime::NetworkBuilder& builder = *into;
    auto group_name = [&](const FlatNode& f) { return prefix.empty() ? f.name : prefix + "/" + f.name; };
    std::vector<GroupId> ids(group_nodes.size());  // group index → the builder's id
    for (std::size_t v : group_nodes) {
      const FlatNode& f = nodes_[v];
      const std::size_t n = elements(*f.in);
      if (f.role == Role::kInput) {
        ids[f.group] = builder.add_group<kernels::RelaySource>(group_name(f), n, kernels::RelaySource::Params{0.5});
        out.inputs.push_back({f.name, *f.in, n, ids[f.group]});
      } else {
        NirNeuron::Params p = neuron_params(f);
        p.start_tick = depth[v];
        ids[f.group] = builder.add_group<NirNeuron>(group_name(f), n, std::move(p));
      }
      out.groups.push_back({f.name, f.type, ids[f.group], *f.in, depth[v]});
    }
    for (auto& [key, link] : links) {
      std::vector<runtime::Connectivity::Synapse> list;
      list.reserve(link.entries.size());
      for (const auto& e : link.entries) list.push_back({e.in, e.out, static_cast<float>(e.weight), e.delay});
      const std::string pre = group_name(nodes_[key.first]), post = group_name(nodes_[key.second]);
      builder.connect(pre + "->" + post, pre, post, runtime::Connectivity::explicit_list(std::move(list)));
    }
    for (auto& [t, values] : constant) {
      const FlatNode& f = nodes_[t];
      if (f.role == Role::kOutput) continue;
      BiasInput bias{ids[f.group], {}, depth[t]};
      for (double v : values) bias.values.push_back(static_cast<float>(v));
      out.biases.push_back(std::move(bias));
    }
    for (std::size_t v = 0; v < nodes_.size(); ++v) {
      const FlatNode& f = nodes_[v];
      if (f.role != Role::kOutput) continue;
      OutputPort port{f.name, *f.in, elements(*f.in), output_sources[v], {}};
      port.bias = constant.count(v) ? constant[v] : std::vector<double>(port.size, 0.0);
      for (auto& s : port.sources) {
        s.depth = depth[group_nodes[s.group]];
        s.group = ids[s.group];
        out.latency = std::max(out.latency, s.depth);
      }
      out.outputs.push_back(std::move(port));
    }
    if (own) out.network = std::make_unique<runtime::Network>(std::move(*own).build());
    return out;
  }

  const NirFile& file_;
  const ImportOptions& options_;
  std::vector<FlatNode> nodes_;
  std::vector<FlatEdge> edges_;
  std::set<std::pair<std::size_t, std::size_t>> recurrent_;
  std::uint64_t compositions_ = 0;
};

}  // namespace

ImportedGraph import_nir(const NirFile& file, const ImportOptions& options) { return Importer(file, options).run(nullptr, ""); }

const OutputSource* unchanged_source(const OutputPort& port) {
  if (port.sources.size() != 1 || std::any_of(port.bias.begin(), port.bias.end(), [](double b) { return b != 0.0; })) return nullptr;
  const OutputSource& source = port.sources.front();
  if (source.map.size() != port.size) return nullptr;
  for (std::size_t k = 0; k < source.map.size(); ++k) {
    const MapEntry& e = source.map[k];
    if (e.in != k || e.out != k || e.delay != 0 || e.weight != 1.0) return nullptr;
  }
  return &source;
}

std::map<float, std::vector<std::uint32_t>> neurons_by_value(const BiasInput& bias) {
  std::map<float, std::vector<std::uint32_t>> out;
  for (std::uint32_t k = 0; k < bias.values.size(); ++k) {
    if (bias.values[k] != 0.0f) out[bias.values[k]].push_back(k);
  }
  return out;
}

ImportedGraph import_nir_into(runtime::NetworkBuilder& builder, const std::string& prefix, const NirFile& file,
                              const ImportOptions& options) {
  return Importer(file, options).run(&builder, prefix);
}

// ---- NirSession ---------------------------------------------------------------------------------

NirSession::NirSession(const ImportedGraph& graph, runtime::Simulator& simulator, std::vector<std::vector<float>> inputs,
                       std::int64_t steps, const ImportLimits& limits)
    : graph_(graph), inputs_(std::move(inputs)), steps_(steps) {
  if (steps_ < 1) throw ConfigError("nir session", "steps", "must be >= 1");
  if (simulator.tick() != 0) throw ConfigError("nir session", "simulator", "must start at tick 0");
  if (inputs_.size() != graph_.inputs.size()) {
    throw ConfigError("nir session", "inputs", std::to_string(inputs_.size()) + " arrays for " +
                                                   std::to_string(graph_.inputs.size()) + " Input nodes");
  }
  for (std::size_t p = 0; p < inputs_.size(); ++p) {
    const InputPort& port = graph_.inputs[p];
    if (inputs_[p].size() != static_cast<std::uint64_t>(steps_) * port.size) {
      throw ConfigError("input '" + port.name + "'", "values",
                        std::to_string(inputs_[p].size()) + " values; expected steps × size = " + std::to_string(steps_) +
                            " × " + std::to_string(port.size));
    }
    for (std::size_t k = 0; k < inputs_[p].size(); ++k) {
      const float v = inputs_[p][k];
      if (v != 0.0f && v != 1.0f) {
        throw ConfigError("input '" + port.name + "'", "values",
                          "step " + std::to_string(k / port.size) + ", element " + std::to_string(k % port.size) + " is " +
                              std::to_string(v) + "; an Input drives spikes, so every value must be 0 or 1");
      }
    }
  }
  std::uint64_t recorded = 0;
  for (const auto& port : graph_.outputs) {
    for (const auto& s : port.sources) {
      const auto same = [&](const Recorded& r) { return r.group == s.group; };
      if (std::any_of(recorded_.begin(), recorded_.end(), same)) continue;
      const std::uint32_t size = static_cast<std::uint32_t>(graph_.network->group(s.group).size());
      recorded += static_cast<std::uint64_t>(ticks()) * size;
      if (recorded > limits.max_recorded_values) {
        throw ConfigError("nir session", "steps",
                          "recording the outputs would hold more than " + std::to_string(limits.max_recorded_values) + " values");
      }
      Recorded r;
      r.group = s.group;
      if (s.spikes) {
        r.spikes.assign(static_cast<std::size_t>(ticks()) * size, 0.0);
      } else {
        std::vector<std::uint32_t> every(size);
        std::iota(every.begin(), every.end(), 0u);
        r.probe = &simulator.add_state_probe(s.group, "v", std::move(every));
      }
      recorded_.push_back(std::move(r));
    }
  }
  inject_tick(simulator, 0);
  simulator.add_input_hook([this](runtime::IoPhase& phase) { inject_tick(phase.simulator(), phase.tick() + 1); });
  simulator.add_output_hook([this](runtime::IoPhase& phase) { record(phase); });
}

void NirSession::inject_tick(runtime::Simulator& simulator, std::int64_t tick) {
  const runtime::Network& network = simulator.network();
  if (tick < steps_) {
    for (std::size_t p = 0; p < inputs_.size(); ++p) {
      const InputPort& port = graph_.inputs[p];
      const NeuronId first = network.group(port.group).first_id();
      const float* values = inputs_[p].data() + static_cast<std::size_t>(tick) * port.size;
      for (std::uint32_t k = 0; k < port.size; ++k) {
        if (values[k] != 0.0f) simulator.inject(first + k, values[k]);
      }
    }
  }
  for (const auto& bias : graph_.biases) {
    if (tick < bias.start_tick) continue;
    const NeuronId first = network.group(bias.group).first_id();
    for (std::uint32_t k = 0; k < bias.values.size(); ++k) {
      if (bias.values[k] != 0.0f) simulator.inject(first + k, bias.values[k]);
    }
  }
}

void NirSession::record(runtime::IoPhase& phase) {
  const std::int64_t t = phase.tick();
  if (t >= ticks()) return;
  const runtime::Network& network = phase.simulator().network();
  const auto spikes = phase.spikes();  // the whole network's, on every rank
  for (Recorded& r : recorded_) {
    if (r.probe != nullptr) continue;  // sampled by the simulator
    const runtime::GroupBase& group = network.group(r.group);
    double* row = r.spikes.data() + static_cast<std::size_t>(t) * group.size();
    const NeuronId first = group.first_id(), last = first + static_cast<NeuronId>(group.size());
    for (auto it = std::lower_bound(spikes.begin(), spikes.end(), first); it != spikes.end() && *it < last; ++it) {
      row[*it - first] = 1.0;
    }
  }
}

double NirSession::recorded_value(const Recorded& r, std::int64_t tick, std::uint32_t in) const {
  const std::size_t size = graph_.network->group(r.group).size();
  const std::size_t at = static_cast<std::size_t>(tick) * size + in;
  if (r.probe == nullptr) return r.spikes[at];
  return at < r.probe->values().size() ? r.probe->values()[at] : 0.0;
}

std::vector<double> NirSession::output(std::size_t port_index) const {
  const OutputPort& port = graph_.outputs.at(port_index);
  std::vector<double> out(static_cast<std::size_t>(steps_) * port.size);
  for (std::int64_t k = 0; k < steps_; ++k) {
    double* row = out.data() + static_cast<std::size_t>(k) * port.size;
    std::copy(port.bias.begin(), port.bias.end(), row);
    for (const auto& source : port.sources) {
      const Recorded& r = *std::find_if(recorded_.begin(), recorded_.end(),
                                        [&](const Recorded& one) { return one.group == source.group; });
      for (const auto& e : source.map) {
        const std::int64_t tick = k + source.depth - static_cast<std::int64_t>(e.delay);
        if (tick < source.depth) continue;
        row[e.out] += e.weight * recorded_value(r, tick, e.in);
      }
    }
  }
  return out;
}

}  // namespace ganglion::nir
