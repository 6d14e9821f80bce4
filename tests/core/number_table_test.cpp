// number_table.hpp's keyed record parser: values land in their fields, defaults stay, and a
// value outside a key's range is refused naming the origin, the line, the key and the range,
// with each bound open or closed as its key declares.
#include "silo/core/number_table.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <limits>

#include "silo/core/text_file.hpp"

namespace silo {
namespace {

struct Probe {
  std::string name = "probe";
  double length = 1.0;
  double ratio = 0.5;
};

const std::vector<NumberKey<Probe>>& probe_keys() {
  static const std::vector<NumberKey<Probe>> keys = {
      {"length", &Probe::length, 0.0, std::numeric_limits<double>::infinity(), true, true, "m", "a length"},
      {"ratio", &Probe::ratio, 0.0, 1.0, false, false, "", "a ratio below one"},
  };
  return keys;
}

std::string message_of(const std::string& text) {
  try {
    parse_number_record(text, "probe.toml", "probe", probe_keys());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(NumberRecord, ValuesLandInTheirFieldsAndDefaultsStay) {
  const Probe p = parse_number_record("[probe]\nname = \"p1\"\nlength = 2.5\n", "probe.toml", "probe", probe_keys());
  EXPECT_EQ(p.name, "p1");
  EXPECT_EQ(p.length, 2.5);
  EXPECT_EQ(p.ratio, 0.5);
}

TEST(NumberRecord, BoundsAreOpenOrClosedAsTheKeyDeclares) {
  EXPECT_EQ(message_of("[probe]\nratio = 0.0\n"), "");  // closed lower bound
  EXPECT_EQ(message_of("[probe]\nratio = 1.0\n"),
            "probe.toml:2: probe.ratio = 1 is out of range (allowed: 0 <= value < 1)");
  EXPECT_EQ(message_of("[probe]\n\nlength = 0.0\n"),
            "probe.toml:3: probe.length = 0 is out of range (allowed: 0 < value)");
}

TEST(TextFile, WrittenAtomicallyAndReadBack) {
  const auto dir = std::filesystem::temp_directory_path() / ("silo_text_file_" + std::to_string(::getpid()));
  const auto file = dir / "sub" / "a.txt";
  write_text_file_atomically(file, "one\ntwo\n", "probe");
  EXPECT_EQ(read_text_file(file).value_or(""), "one\ntwo\n");
  EXPECT_FALSE(read_text_file(dir / "missing.txt").has_value());
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(file.parent_path())) ++entries;
  EXPECT_EQ(entries, 1u);  // no temporary file left beside it
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace silo
