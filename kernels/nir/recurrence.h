// ganglion/kernels/nir/recurrence.h — which links of a group graph are recurrent, by the rule of NIRTorch's
// executor (github neuromorphs/NIRTorch `nirtorch/nir_interpreter.py`): a link back to a node on the
// current path from the inputs reads the previous step. The importer applies it to the graph it reads and
// the exporter to the graph it writes, so a written file reads back with the timing it was written with.
//
//   recurrent_links(is_input, successors): nodes are numbered in name order (the order in which HDF5
//   lists a group's links), successors[v] ascending. Depth-first from every input node in order, then
//   from every node not yet reached, in order; returns the (from, to) links that close a cycle.
#pragma once

#include <cstddef>
#include <set>
#include <utility>
#include <vector>

namespace ganglion::nir {

inline std::set<std::pair<std::size_t, std::size_t>> recurrent_links(const std::vector<bool>& is_input,
                                                                     const std::vector<std::vector<std::size_t>>& successors) {
  std::set<std::pair<std::size_t, std::size_t>> recurrent;
  std::vector<int> state(successors.size(), 0);  // 0 unseen, 1 on the path, 2 done
  // Depth-first with an explicit stack of (node, next successor), so a long chain cannot overflow the
  // call stack.
  std::vector<std::pair<std::size_t, std::size_t>> stack;
  auto visit = [&](std::size_t root) {
    state[root] = 1;
    stack.push_back({root, 0});
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next == successors[v].size()) {
        state[v] = 2;
        stack.pop_back();
        continue;
      }
      const std::size_t w = successors[v][next++];
      if (state[w] == 1) {
        recurrent.insert({v, w});
      } else if (state[w] == 0) {
        state[w] = 1;
        stack.push_back({w, 0});
      }
    }
  };
  for (std::size_t v = 0; v < successors.size(); ++v) {
    if (is_input[v] && state[v] == 0) visit(v);
  }
  for (std::size_t v = 0; v < successors.size(); ++v) {
    if (state[v] == 0) visit(v);
  }
  return recurrent;
}

}  // namespace ganglion::nir
