#include "ctxmap/core/config_fields.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "ctxmap/core/error.hpp"
#include "temp_dir.hpp"

namespace ctxmap::core {
namespace {

struct Inner {
  double gain = 1.5;
  int count = 3;
  std::string mode = "fast";
  bool operator==(const Inner&) const = default;
};

template <class V>
void visit_fields(V& v, Inner& c) {
  v.field("gain", c.gain, "amplification factor");
  v.field("count", c.count, "how many passes");
  v.choice("mode", c.mode, {"fast", "exact"}, "which algorithm");
}

struct Item {
  std::string name;
  double size = 1.0;
  bool operator==(const Item&) const = default;
};

template <class V>
void visit_fields(V& v, Item& c) {
  v.required("name", c.name, "object name");
  v.field("size", c.size, "edge length [m]");
}

struct Outer {
  std::string id;
  double rate_hz = 10.0;
  bool verbose = false;
  Inner inner;
  std::vector<Item> items;
  std::array<double, 3> offset{0.5, -1.0, 2.0};
  std::vector<int> ids{1, 2};
  XyzRpy pose;
  bool operator==(const Outer&) const = default;
};

template <class V>
void visit_fields(V& v, Outer& c) {
  v.required("id", c.id, "unique run id");
  v.field("rate_hz", c.rate_hz, "frame rate [Hz]");
  v.field("verbose", c.verbose, "print more");
  v.section("inner", c.inner, "inner settings");
  v.list("items", c.items, "objects in the scene");
  v.field("offset", c.offset, "xyz offset [m]");
  v.field("ids", c.ids, "numeric ids");
  v.section("pose", c.pose, "mounting pose");
}

struct Root {
  Outer outer;
  bool operator==(const Root&) const = default;
};

template <class V>
void visit_fields(V& v, Root& c) {
  v.section("outer", c.outer, "the outer section");
}

Outer read_outer(const std::string& text, const std::string& file = "cfg.yaml") {
  Outer out;
  read_yaml(YAML::Load(text), out, file);
  return out;
}

// Runs f, expects a core::Error and returns it.
Error expect_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return Error("wrong type");
  }
  ADD_FAILURE() << "no exception";
  return Error("none");
}

TEST(ConfigFields, ValuesLand) {
  const Outer c = read_outer(R"(
id: run7
rate_hz: 12.5
verbose: true
inner:
  gain: 0.25
  count: 9
  mode: exact
items:
  - name: box
    size: 0.4
  - name: chair
offset: [1, 2, 3]
ids: [7]
pose: {x: 0.3, z: 1.0, pitch: 0.17}
)");
  EXPECT_EQ(c.id, "run7");
  EXPECT_EQ(c.rate_hz, 12.5);
  EXPECT_TRUE(c.verbose);
  EXPECT_EQ(c.inner.gain, 0.25);
  EXPECT_EQ(c.inner.count, 9);
  EXPECT_EQ(c.inner.mode, "exact");
  ASSERT_EQ(c.items.size(), 2u);
  EXPECT_EQ(c.items[0], (Item{"box", 0.4}));
  EXPECT_EQ(c.items[1], (Item{"chair", 1.0}));  // size keeps its default inside a list
  EXPECT_EQ(c.offset, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(c.ids, std::vector<int>{7});
  EXPECT_EQ(c.pose, (XyzRpy{0.3, 0, 1.0, 0, 0.17, 0}));
}

TEST(ConfigFields, MissingOptionalKeepsDefault) {
  const Outer c = read_outer("id: x\ninner:\n  count: 4\nrate_hz: ~\n");
  Outer expected;
  expected.id = "x";
  expected.inner.count = 4;
  EXPECT_EQ(c, expected);
  EXPECT_EQ(c.rate_hz, 10.0);
  EXPECT_EQ(c.inner.gain, 1.5);
  EXPECT_EQ(c.inner.mode, "fast");
  EXPECT_EQ(c.offset, (std::array<double, 3>{0.5, -1.0, 2.0}));
}

TEST(ConfigFields, UnknownKeyNamesFileLineAndPath) {
  const std::string text = "outer:\n  inner:\n    typo: 3\n  id: a\n";
  Root r;
  const Error e = expect_error([&] { read_yaml(YAML::Load(text), r, "cfg.yaml"); });
  const std::string what = e.what();
  EXPECT_NE(what.find("cfg.yaml:3: outer.inner.typo"), std::string::npos) << what;
  EXPECT_NE(what.find("unknown key"), std::string::npos) << what;
  // The message lists the spellings that are known there.
  EXPECT_NE(what.find("gain"), std::string::npos) << what;
  EXPECT_EQ(e.location().file, "cfg.yaml");
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().field, "outer.inner.typo");

  // At top level, and with a path prefix given to read_yaml.
  const Error top = expect_error([] { read_outer("id: a\nrate: 3\n", "top.yaml"); });
  EXPECT_NE(std::string(top.what()).find("top.yaml:2: rate:"), std::string::npos) << top.what();
  Outer o;
  const Error pre =
      expect_error([&] { read_yaml(YAML::Load("id: a\nbogus: 1\n"), o, "p.yaml", "camera"); });
  EXPECT_EQ(pre.location().field, "camera.bogus");
  EXPECT_EQ(pre.location().line, 2);
  // Inside a list element.
  const Error item = expect_error(
      [] { read_outer("id: a\nitems:\n  - name: a\n  - name: b\n    colour: red\n"); });
  EXPECT_EQ(item.location().field, "items[1].colour");
  EXPECT_EQ(item.location().line, 5);
}

TEST(ConfigFields, WrongTypeNamesTheField) {
  const Error e = expect_error([] { read_outer("id: a\ninner:\n  gain: abc\n"); });
  const std::string what = e.what();
  EXPECT_NE(what.find("cfg.yaml:3: inner.gain"), std::string::npos) << what;
  EXPECT_NE(what.find("abc"), std::string::npos) << what;
  EXPECT_NE(what.find("number"), std::string::npos) << what;

  EXPECT_EQ(expect_error([] { read_outer("id: a\ninner: {count: 2.5}\n"); }).location().field,
            "inner.count");
  EXPECT_EQ(expect_error([] { read_outer("id: a\nverbose: maybe\n"); }).location().field,
            "verbose");
  EXPECT_EQ(expect_error([] { read_outer("id: a\nrate_hz: .nan\n"); }).location().field, "rate_hz");
  EXPECT_EQ(expect_error([] { read_outer("id: a\nrate_hz: [1, 2]\n"); }).location().field,
            "rate_hz");
  EXPECT_EQ(expect_error([] { read_outer("id: a\ninner: 5\n"); }).location().field, "inner");
  EXPECT_EQ(expect_error([] { read_outer("id: a\nitems: {name: x}\n"); }).location().field,
            "items");
  EXPECT_EQ(expect_error([] { read_outer("id: a\noffset: [1, 2]\n"); }).location().field, "offset");
  EXPECT_EQ(expect_error([] { read_outer("id: a\noffset: [1, x, 2]\n"); }).location().field,
            "offset[1]");
  EXPECT_EQ(expect_error([] { read_outer("id: a\nids: [1, 2, x]\n"); }).location().field, "ids[2]");
}

TEST(ConfigFields, ChoiceListsAllowedOptions) {
  const Error e = expect_error([] { read_outer("id: a\ninner:\n  mode: slow\n"); });
  const std::string what = e.what();
  EXPECT_NE(what.find("cfg.yaml:3: inner.mode"), std::string::npos) << what;
  EXPECT_NE(what.find("slow"), std::string::npos) << what;
  EXPECT_NE(what.find("fast"), std::string::npos) << what;
  EXPECT_NE(what.find("exact"), std::string::npos) << what;
  // Choices are exact (case-sensitive).
  EXPECT_EQ(expect_error([] { read_outer("id: a\ninner: {mode: Fast}\n"); }).location().field,
            "inner.mode");
}

TEST(ConfigFields, RequiredMissing) {
  const Error e = expect_error([] { read_outer("rate_hz: 3\n"); });
  EXPECT_EQ(e.location().field, "id");
  EXPECT_EQ(e.location().file, "cfg.yaml");
  EXPECT_NE(std::string(e.what()).find("required"), std::string::npos) << e.what();
  // null counts as missing.
  EXPECT_EQ(expect_error([] { read_outer("id: ~\n"); }).location().field, "id");
  // Inside a list element.
  const Error item = expect_error([] { read_outer("id: a\nitems:\n  - name: a\n  - size: 2\n"); });
  EXPECT_EQ(item.location().field, "items[1].name");
  EXPECT_NE(std::string(item.what()).find("required"), std::string::npos);
}

TEST(ConfigFields, DocumentMustBeAMapping) {
  EXPECT_EQ(expect_error([] { read_outer("[1, 2]"); }).location().file, "cfg.yaml");
  EXPECT_EQ(expect_error([] { read_outer("just text"); }).location().file, "cfg.yaml");
}

TEST(ConfigFields, DefaultsPrinterShowsEveryKeyWithDefaultAndDoc) {
  Outer defaults;
  defaults.id = "demo";
  const std::string text = describe_defaults(defaults);
  for (const char* expected : {
           "id: demo  # unique run id (required)\n",
           "rate_hz: 10  # frame rate [Hz]\n",
           "verbose: false  # print more\n",
           "inner:  # inner settings\n",
           "  gain: 1.5  # amplification factor\n",
           "  count: 3  # how many passes\n",
           "  mode: fast  # which algorithm [fast|exact]\n",
           "items:  # objects in the scene",
           "    name: \"\"  # object name (required)\n",
           "    size: 1  # edge length [m]\n",
           "offset: [0.5, -1, 2]  # xyz offset [m]\n",
           "ids: [1, 2]  # numeric ids\n",
           "pose:  # mounting pose\n",
           "  pitch: 0  # [rad]; positive tilts the x axis down\n",
       }) {
    EXPECT_NE(text.find(expected), std::string::npos) << "missing: " << expected << "in:\n" << text;
  }
  // Every key appears once, in declaration order.
  EXPECT_LT(text.find("rate_hz"), text.find("inner:"));
  EXPECT_LT(text.find("gain"), text.find("items"));
  // Nested sections are indented further.
  Root root;
  const std::string nested = describe_defaults(root);
  EXPECT_EQ(nested.find("outer:  # the outer section\n  id: "), 0u) << nested;
  EXPECT_NE(nested.find("\n  inner:  # inner settings\n    gain: 1.5  # amplification factor\n"),
            std::string::npos)
      << nested;
}

TEST(ConfigFields, WriterReaderRoundTrip) {
  Outer c;
  c.id = "run 42: test";  // needs quoting
  c.rate_hz = 1.0 / 3.0;
  c.verbose = true;
  c.inner = {0.1, -7, "exact"};
  c.items = {{"box", 0.2}, {"true", 12345.678901234567}, {"~", 1e-9}};
  c.offset = {std::numbers::pi, -0.0, 1e300};
  c.ids = {};
  c.pose = {0.3, 0.0, 1.0, -0.1, 0.17453292519943295, 3.0};

  const std::string text = YAML::Dump(to_yaml(c));
  Outer back;
  read_yaml(YAML::Load(text), back, "written.yaml");
  EXPECT_EQ(back, c) << text;

  // Through a nested section as well.
  Root r;
  r.outer = c;
  Root rback;
  read_yaml(YAML::Load(YAML::Dump(to_yaml(r))), rback, "written.yaml");
  EXPECT_EQ(rback, r);

  // Defaults round-trip too.
  Outer d;
  d.id = "d";
  Outer dback;
  read_yaml(YAML::Load(YAML::Dump(to_yaml(d))), dback, "written.yaml");
  EXPECT_EQ(dback, d);
}

// A config file holding `text`, in a temporary directory removed with it.
class TempFile {
 public:
  explicit TempFile(const std::string& text) { std::ofstream(file_) << text; }
  std::string path() const { return file_.string(); }

 private:
  ctxmap::testing::TempDir dir_{"core-cfg"};
  std::filesystem::path file_ = dir_ / "config.yaml";
};

TEST(ConfigFields, LoadYamlFile) {
  TempFile good("id: file\ninner:\n  gain: 2\n");
  Outer c;
  read_yaml(load_yaml_file(good.path()), c, good.path());
  EXPECT_EQ(c.id, "file");
  EXPECT_EQ(c.inner.gain, 2.0);

  TempFile bad("id: a\ninner: [1, 2\nrate_hz: 3\n");
  const Error syntax = expect_error([&] { load_yaml_file(bad.path()); });
  EXPECT_EQ(syntax.location().file, bad.path());
  EXPECT_GT(syntax.location().line, 1);
  EXPECT_NE(std::string(syntax.what()).find("YAML syntax error"), std::string::npos);

  TempFile typo("id: a\n\n\ninner:\n  gian: 2\n");
  const Error e = expect_error([&] {
    Outer o;
    read_yaml(load_yaml_file(typo.path()), o, typo.path());
  });
  EXPECT_EQ(std::string(e.what()).find(typo.path() + ":5: inner.gian: unknown key"), 0u)
      << e.what();

  const Error missing = expect_error([] { load_yaml_file("/nonexistent/ctxmap/none.yaml"); });
  EXPECT_EQ(missing.location().file, "/nonexistent/ctxmap/none.yaml");
}

struct Bounded {
  double resolution = 0.05;
  int workers = 4;
  double jitter = 0.2;
  std::string url = "http://localhost";
  Inner inner;
};

template <class V>
void visit_fields(V& v, Bounded& c) {
  v.field("resolution", c.resolution, "cell size [m]", above(0.0));
  v.field("workers", c.workers, "threads", at_least(1));
  v.field("jitter", c.jitter, "fraction", in_range(0.0, 1.0));
  v.field("url", c.url, "where");
  v.rule("url", c.url.starts_with("http://"), "must start with http://");
  v.section("inner", c.inner, "nested");
}

// Reads `text` into a fresh struct (a failed read leaves the fields read so far behind).
Error bounded_error(const std::string& text) {
  Bounded b;
  return expect_error([&] { read_yaml(YAML::Load(text), b, "b.yaml"); });
}

TEST(ConfigFields, BoundsNameFileLineAndKey) {
  const Error zero = bounded_error("workers: 2\nresolution: 0\n");
  EXPECT_EQ(zero.location().file, "b.yaml");
  EXPECT_EQ(zero.location().line, 2);
  EXPECT_EQ(zero.location().field, "resolution");
  EXPECT_EQ(zero.message(), "must be > 0 (got 0)");
  EXPECT_EQ(bounded_error("workers: -3\n").message(), "must be >= 1 (got -3)");
  EXPECT_EQ(bounded_error("jitter: 1.5\n").message(), "must be in [0, 1] (got 1.5)");
  const Error rule = bounded_error("\nurl: file:///etc/passwd\n");
  EXPECT_EQ(rule.location().line, 2);
  EXPECT_EQ(rule.location().field, "url");
  EXPECT_EQ(rule.message(), "must start with http://");
  // Values inside the bounds land.
  Bounded b;
  read_yaml(YAML::Load("workers: 1\njitter: 1\nresolution: 0.1\n"), b, "b.yaml");
  EXPECT_EQ(b.workers, 1);
  EXPECT_DOUBLE_EQ(b.jitter, 1.0);
}

TEST(ConfigFields, ValidateGivesTheReadersMessageWithoutTheFile) {
  Bounded b;
  EXPECT_NO_THROW(validate(b, "sec"));
  b.workers = 0;
  const Error e = expect_error([&] { validate(b, "sec"); });
  EXPECT_EQ(e.location().field, "sec.workers");
  EXPECT_EQ(e.message(), "must be >= 1 (got 0)");
  EXPECT_TRUE(e.location().file.empty());
  b.workers = 1;
  b.url = "ftp://x";
  EXPECT_EQ(expect_error([&] { validate(b); }).location().field, "url");
  b.url = "http://x";
  b.inner.mode = "slow";  // a choice set in code
  EXPECT_EQ(expect_error([&] { validate(b); }).location().field, "inner.mode");
}

TEST(ConfigFields, DuplicateKeyIsAnError) {
  const Error e = bounded_error("workers: 2\njitter: 0.1\nworkers: 3\n");
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().field, "workers");
  EXPECT_EQ(e.message(), "duplicate key");
}

TEST(ConfigFields, DefaultsPrinterNamesTheBounds) {
  const std::string text = describe_defaults(Bounded{});
  EXPECT_NE(text.find("resolution: 0.05  # cell size [m] (must be > 0)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("(must be in [0, 1])"), std::string::npos) << text;
}

TEST(Error, FormatsKnownParts) {
  EXPECT_EQ(format_error("boom", {}), "boom");
  EXPECT_EQ(format_error("boom", {"a.yaml", 0, ""}), "a.yaml: boom");
  EXPECT_EQ(format_error("boom", {"a.yaml", 12, ""}), "a.yaml:12: boom");
  EXPECT_EQ(format_error("boom", {"a.yaml", 12, "x.y"}), "a.yaml:12: x.y: boom");
  EXPECT_EQ(format_error("boom", {"", 0, "x.y"}), "x.y: boom");
  const Error e("bad value", {"f.csv", 3, "col"});
  EXPECT_STREQ(e.what(), "f.csv:3: col: bad value");
  EXPECT_EQ(e.message(), "bad value");
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().field, "col");
}

}  // namespace
}  // namespace ctxmap::core
