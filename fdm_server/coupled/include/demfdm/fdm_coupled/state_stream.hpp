#pragma once
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <vector>

namespace demfdm::fdm_coupled {

// Raw little-endian-host values and length-prefixed vectors of the coupled side's checkpoint state (written and
// read by the same build: a checkpoint is for resuming a run, not an exchange format). Reads throw
// std::runtime_error on a truncated stream or a length above `limit` (a corrupt file allocates nothing).
template <typename T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void put_vector(std::ostream& o, const std::vector<T>& v) {
  put<std::uint64_t>(o, v.size());
  o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <typename T>
T get(std::istream& i) {
  T v{};
  i.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!i) throw std::runtime_error("coupled FDM checkpoint is truncated");
  return v;
}
template <typename T>
void get_vector(std::istream& i, std::vector<T>& v, std::uint64_t limit) {
  const auto n = get<std::uint64_t>(i);
  if (n > limit) throw std::runtime_error("coupled FDM checkpoint holds an array longer than its grid allows");
  v.resize(n);
  i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!i) throw std::runtime_error("coupled FDM checkpoint is truncated");
}

}  // namespace demfdm::fdm_coupled
