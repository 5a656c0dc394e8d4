#include "io/ply_body.hpp"

#include <cctype>
#include <cstring>

#include "convect/core/error.hpp"

namespace convect::core::io {
namespace {

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

std::uint16_t byteswap(std::uint16_t v) { return __builtin_bswap16(v); }
std::uint32_t byteswap(std::uint32_t v) { return __builtin_bswap32(v); }
std::uint64_t byteswap(std::uint64_t v) { return __builtin_bswap64(v); }

// The value of type T stored at `p`, with its bytes reversed when `swap` is set.
template <class T, class Bits>
T load(const char* p, bool swap) {
  static_assert(sizeof(T) == sizeof(Bits));
  Bits bits;
  std::memcpy(&bits, p, sizeof bits);
  if (swap) bits = byteswap(bits);
  T value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

double decode(const char* p, PlyType type, bool swap) {
  switch (type) {
    case PlyType::int8:
      return static_cast<signed char>(*p);
    case PlyType::uint8:
      return static_cast<unsigned char>(*p);
    case PlyType::int16:
      return load<std::int16_t, std::uint16_t>(p, swap);
    case PlyType::uint16:
      return load<std::uint16_t, std::uint16_t>(p, swap);
    case PlyType::int32:
      return load<std::int32_t, std::uint32_t>(p, swap);
    case PlyType::uint32:
      return load<std::uint32_t, std::uint32_t>(p, swap);
    case PlyType::float32:
      return load<float, std::uint32_t>(p, swap);
    case PlyType::float64:
      return load<double, std::uint64_t>(p, swap);
  }
  return 0;
}

// "vertices" for "vertex", "<name>s" otherwise: the words of count messages.
std::string ply_plural(const std::string& element_name) {
  return element_name == "vertex" ? "vertices" : element_name + "s";
}

}  // namespace

PlyBody::PlyBody(TextScanner& text, const PlyHeader& header)
    : text_(text),
      file_(text.file()),
      header_(header),
      binary_(header.encoding != PlyEncoding::ascii),
      swap_((header.encoding == PlyEncoding::binary_big_endian) != kHostBigEndian) {}

const PlyElement* PlyBody::next_element() {
  if (element_ != nullptr) skip_rest();
  if (next_element_ == header_.elements.size()) {
    if (!finished_) check_trailing_data();
    finished_ = true;
    element_ = nullptr;
    return nullptr;
  }
  element_ = &header_.elements[next_element_++];
  next_record_ = 0;
  fixed_size_ = element_->fixed_size();
  record_size_ = 0;
  for (const auto& property : element_->properties) record_size_ += ply_type_size(property.type);
  select({});
  return element_;
}

void PlyBody::select(const std::vector<std::size_t>& scalars, std::optional<std::size_t> list) {
  slots_.assign(element_->properties.size(), std::nullopt);
  fields_.clear();
  for (std::size_t slot = 0; slot < scalars.size(); ++slot) slots_[scalars[slot]] = slot;
  list_ = list;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < element_->properties.size(); ++i) {
    if (slots_[i]) fields_.push_back({offset, element_->properties[i].type, *slots_[i]});
    offset += ply_type_size(element_->properties[i].type);
  }
}

bool PlyBody::read_record(double* scalars, std::vector<double>* list) {
  if (element_ == nullptr || next_record_ == element_->count) return false;
  if (binary_)
    read_binary(scalars, list);
  else
    read_ascii(scalars, list);
  ++next_record_;
  return true;
}

void PlyBody::read_ascii(double* scalars, std::vector<double>* list) {
  std::string_view line;
  do {
    if (!text_.next_line(line)) text_.fail_truncated(element_->count, next_record_, ply_plural(element_->name));
  } while (is_blank(line));
  const auto record = [&] { return element_->name + " " + std::to_string(next_record_); };
  Tokens tokens(line);
  std::size_t used = 0;
  const auto next_token = [&](const PlyProperty& property) {
    std::string_view token;
    if (!tokens.next(token))
      text_.fail("too few values for " + record() + ": property '" + property.name + "' missing");
    ++used;
    return token;
  };
  if (list != nullptr) list->clear();
  for (std::size_t i = 0; i < element_->properties.size(); ++i) {
    const PlyProperty& property = element_->properties[i];
    if (!property.list_count_type) {
      const double value = text_.number(next_token(property));
      if (slots_[i]) scalars[*slots_[i]] = value;
      continue;
    }
    const std::uint64_t length = text_.count(next_token(property), "list length");
    const bool keep = list != nullptr && list_ == i;
    for (std::uint64_t k = 0; k < length; ++k) {
      const double value = text_.number(next_token(property));
      if (keep) list->push_back(value);
    }
  }
  if (const std::size_t extra = tokens.remaining(); extra > 0)
    text_.fail("too many values for " + record() + ": expected " + std::to_string(used) + ", found " +
               std::to_string(used + extra));
}

void PlyBody::read_binary(double* scalars, std::vector<double>* list) {
  record_start_ = file_.offset();
  if (fixed_size_) {
    if (file_.fill(record_size_) < record_size_) fail_truncated();
    const char* record = file_.data();
    for (const Field& field : fields_) scalars[field.slot] = decode(record + field.offset, field.type, swap_);
    file_.consume(record_size_);
    return;
  }
  if (list != nullptr) list->clear();
  for (std::size_t i = 0; i < element_->properties.size(); ++i) {
    const PlyProperty& property = element_->properties[i];
    if (!property.list_count_type) {
      const double value = take(property.type);
      if (slots_[i]) scalars[*slots_[i]] = value;
      continue;
    }
    const double length = take(*property.list_count_type);
    if (length < 0) fail("negative list length in " + element_->name + " " + std::to_string(next_record_));
    const auto count = static_cast<std::uint64_t>(length);
    if (list != nullptr && list_ == i) {
      for (std::uint64_t k = 0; k < count; ++k) list->push_back(take(property.type));
    } else if (!file_.skip(count * ply_type_size(property.type))) {
      fail_truncated();
    }
  }
}

double PlyBody::take(PlyType type) {
  const std::size_t size = ply_type_size(type);
  if (file_.fill(size) < size) fail_truncated();
  const double value = decode(file_.data(), type, swap_);
  file_.consume(size);
  return value;
}

void PlyBody::skip_rest() {
  if (binary_ && fixed_size_) {
    const std::uint64_t remaining = element_->count - next_record_;
    if (record_size_ == 0 || remaining == 0) return;
    const std::uint64_t left = file_.offset() < file_.size() ? file_.size() - file_.offset() : 0;
    const std::uint64_t present = left / record_size_;
    if (remaining > present) {
      next_record_ += present;
      record_start_ = file_.offset() + present * record_size_;
      fail_truncated();
    }
    file_.skip(remaining * record_size_);
    next_record_ = element_->count;
    return;
  }
  select({});
  while (read_record(nullptr, nullptr)) {
  }
}

void PlyBody::check_trailing_data() {
  if (binary_) {
    // White space only (a writer's closing newline) may follow; anything else is data the
    // header does not declare, a count too small.
    const std::uint64_t at = file_.offset();
    for (std::size_t n; (n = file_.fill(1 << 16)) > 0; file_.consume(n))
      for (std::size_t k = 0; k < n; ++k)
        if (!std::isspace(static_cast<unsigned char>(file_.data()[k]))) {
          const std::uint64_t extra = file_.size() - at;
          throw InputError(file_.path(), byte_location(at),
                           "more data than the header declares (" + std::to_string(extra) +
                               (extra == 1 ? " byte" : " bytes") + " after the last element)");
        }
    return;
  }
  std::string_view line;
  while (text_.next_line(line))
    if (!is_blank(line)) text_.fail("more data than the header declares");
}

void PlyBody::fail(const std::string& problem) const {
  if (!binary_) text_.fail(problem);
  throw InputError(file_.path(), byte_location(record_start_), problem);
}

void PlyBody::fail_truncated() const {
  fail("truncated: expected " + std::to_string(element_->count) + " " + ply_plural(element_->name) +
       ", file ends after " + std::to_string(next_record_));
}

}  // namespace convect::core::io
