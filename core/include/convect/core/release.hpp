#pragma once
// Giving a container's memory back. `v = {}` does not for a std::vector: the braces pick the
// assignment from an empty initializer list, which keeps the capacity. The stream's eviction
// rebuild meant to free its finality queue and scratch lists that way before its archive, and
// held them beside it instead (fifty-second session: 46 MB of the 16M scan's peak).
namespace convect::core {

/// Empties `c` and frees what it holds.
template <class Container>
void release(Container& c) {
  Container().swap(c);
}

}  // namespace convect::core
