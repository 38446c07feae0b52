// The SDK's library machinery (sdk/plugin.hpp) compiled into the test: MRA_SDK_PLUGINS with a
// domain, two schedulers and a planner entry in one library; descriptors with params from the
// spec and from a class's params(); factories that list them and dispatch create by id; and the
// scheduler binding's two forms of reset.
#include <mra/sdk/plugin.hpp>

#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

namespace {

// A one-cell domain: enough for the binding to build its vtable.
class Dot {
 public:
  explicit Dot(const mra::sdk::Config& config) { config.reject_unknown_keys({"size"}); }
  uint32_t state_words() const { return 1; }
  uint32_t max_successors() const { return 1; }
  const std::vector<std::string>& resolution_names() const { return names_; }
  void expand(const int32_t*, uint32_t, mra_successor_batch&) const {}
  void evaluate(const int32_t*, double* h, uint32_t* mask, uint32_t* flags) const {
    h[0] = 0;
    *mask = 1;
    *flags = MRA_STATE_FLAG_GOAL;
  }
  std::vector<mra::sdk::Problem> load_problems(const mra::sdk::Config&) { return {}; }
  void set_problem(const mra::sdk::Problem&) {}
  std::string state_to_text(const int32_t*) const { return "dot"; }
  static std::vector<mra::sdk::Param> params() {
    return {{MRA_PARAM_INTEGER, "size", "1", "cells", true}};
  }

 private:
  std::vector<std::string> names_{"1"};
};

// A scheduler of the older form: reset(queue_count).
class CountReset {
 public:
  CountReset(const mra::sdk::Config&, uint64_t) {}
  void reset(uint32_t queue_count) { last_count = queue_count; }
  uint32_t choose(const mra_queue_stats*, uint32_t) { return 0; }
  static uint32_t last_count;
};
uint32_t CountReset::last_count = 0;

// A scheduler of the 3.0 form: reset(search info). Records what it saw.
class InfoReset {
 public:
  InfoReset(const mra::sdk::Config&, uint64_t) {}
  void reset(const mra_search_info& search) {
    seen.clear();
    stride = search.queues[0].struct_size;
    for (uint32_t i = 0; i < search.queue_count; ++i)
      seen += std::string(i ? "; " : "") + search.queues[i].resolution_name + "/" +
              search.queues[i].heuristic_name + " w" + std::to_string(int(search.queues[i].weight));
    seen += std::string(" w2 ") + std::to_string(int(search.w2)) + " " + search.variant;
  }
  uint32_t choose(const mra_queue_stats*, uint32_t) { return 0; }
  static std::string seen;
  static uint32_t stride;
};
std::string InfoReset::seen;
uint32_t InfoReset::stride = 0;

// A planner binding as sdk/planner.hpp provides one: only its create's signature matters here.
struct FakePlannerBinding {
  static mra_status create(const mra_host*, const mra_config*, const mra_domain* domain,
                           mra_planner** out, mra_error*) {
    *out = nullptr;
    last_domain = domain;
    return MRA_ERROR_UNSUPPORTED;
  }
  static std::vector<mra::sdk::Param> params() {
    return {{MRA_PARAM_NUMBER, "w1", "2", "the inadmissible queues' weight", true}};
  }
  static const mra_domain* last_domain;
};
const mra_domain* FakePlannerBinding::last_domain = nullptr;

}  // namespace

MRA_SDK_PLUGINS(
    mra::sdk::domain<Dot>({"test.dot",
                           "Dot",
                           "1.2.3",
                           "one cell",
                           {{MRA_PARAM_STRING, "label", "", "a name", false}}}),
    mra::sdk::scheduler<CountReset>({"test.count_reset", "", "0.1.0", "reset(queue_count)"}),
    mra::sdk::scheduler<InfoReset>({"test.info_reset", "Info", "0.1.0", "reset(search)"}),
    mra::sdk::make_entry<FakePlannerBinding>({"test.planner", "Planner", "0.0.1", "fake"},
                                             &FakePlannerBinding::create))

namespace {

struct Error {
  char text[256] = "";
  mra_error raw{sizeof(mra_error), mra_message_buffer{text, sizeof text}, nullptr};
};

const mra_config_node kNull{
    sizeof(mra_config_node), MRA_CONFIG_NULL, "", nullptr, 0, nullptr, "test.yaml", 0, 0};
const mra_config kConfig{sizeof(mra_config), &kNull, ""};

template <class Factory>
const Factory& factory(const char* id) {
  const auto* f = static_cast<const Factory*>(mra_entry.get_factory(id));
  REQUIRE(f != nullptr);
  REQUIRE(f->struct_size == sizeof(Factory));
  return *f;
}

}  // namespace

TEST_CASE("MRA_SDK_PLUGINS offers one factory per kind that lists its plugins", "[sdk]") {
  CHECK(mra_entry.abi_major == MRA_ABI_VERSION_MAJOR);
  CHECK(mra_entry.min_host_minor == 0u);
  CHECK(mra_entry.get_factory("mra.domain_factory/2") == nullptr);
  CHECK(mra_entry.get_factory(nullptr) == nullptr);
  const auto& d = factory<mra_domain_factory>(MRA_DOMAIN_FACTORY_ID);
  REQUIRE(d.count(&d) == 1u);
  const mra_plugin_descriptor* dot = d.get_descriptor(&d, 0);
  REQUIRE(dot != nullptr);
  CHECK(std::string(dot->id) == "test.dot");
  CHECK(std::string(dot->name) == "Dot");
  CHECK(std::string(dot->version) == "1.2.3");
  // The spec's params, then the class's params().
  REQUIRE(dot->param_count == 2u);
  CHECK(std::string(dot->params[0]->key) == "label");
  CHECK(dot->params[0]->kind == MRA_PARAM_STRING);
  CHECK(dot->params[0]->flags == 0u);
  CHECK(std::string(dot->params[1]->key) == "size");
  CHECK(dot->params[1]->flags == MRA_PARAM_FLAG_SWEEP);
  CHECK(std::string(dot->params[1]->default_value) == "1");
  CHECK(dot->params[1]->struct_size == sizeof(mra_param_info));
  CHECK(d.get_descriptor(&d, 1) == nullptr);

  const auto& s = factory<mra_scheduler_factory>(MRA_SCHEDULER_FACTORY_ID);
  REQUIRE(s.count(&s) == 2u);
  CHECK(std::string(s.get_descriptor(&s, 0)->id) == "test.count_reset");
  CHECK(std::string(s.get_descriptor(&s, 0)->name) == "test.count_reset");  // "" is the id
  CHECK(s.get_descriptor(&s, 0)->params == nullptr);
  CHECK(std::string(s.get_descriptor(&s, 1)->id) == "test.info_reset");

  const auto& p = factory<mra_planner_factory>(MRA_PLANNER_FACTORY_ID);
  REQUIRE(p.count(&p) == 1u);
  const mra_plugin_descriptor* planner = p.get_descriptor(&p, 0);
  CHECK(std::string(planner->id) == "test.planner");
  REQUIRE(planner->param_count == 1u);
  CHECK(std::string(planner->params[0]->key) == "w1");
}

TEST_CASE("the factories create by plugin id, and refuse an id they do not hold", "[sdk]") {
  const auto& d = factory<mra_domain_factory>(MRA_DOMAIN_FACTORY_ID);
  Error e;
  mra_domain* domain = reinterpret_cast<mra_domain*>(&e);  // create must reset it
  CHECK(d.create(&d, nullptr, "test.info_reset", &kConfig, &domain, &e.raw) == MRA_ERROR_NOT_FOUND);
  CHECK(domain == nullptr);
  CHECK_THAT(e.text, Catch::Contains("no plugin 'test.info_reset' of this kind in the library"));
  CHECK(d.create(&d, nullptr, nullptr, &kConfig, &domain, &e.raw) == MRA_ERROR_NOT_FOUND);
  REQUIRE(d.create(&d, nullptr, "test.dot", &kConfig, &domain, &e.raw) == MRA_OK);
  REQUIRE(domain != nullptr);
  char text[16];
  const int32_t state = 0;
  CHECK(domain->state_to_text(domain, &state, mra_message_buffer{text, sizeof text}) == MRA_OK);
  CHECK(std::string(text) == "dot");
  domain->destroy(domain);

  const auto& s = factory<mra_scheduler_factory>(MRA_SCHEDULER_FACTORY_ID);
  mra_scheduler* scheduler = nullptr;
  CHECK(s.create(&s, nullptr, "test.dot", &kConfig, 1, &scheduler, &e.raw) == MRA_ERROR_NOT_FOUND);
  CHECK(scheduler == nullptr);

  const auto& p = factory<mra_planner_factory>(MRA_PLANNER_FACTORY_ID);
  mra_planner* planner = nullptr;
  const mra_domain* adapter = reinterpret_cast<const mra_domain*>(&kConfig);
  CHECK(p.create(&p, nullptr, "test.planner", &kConfig, adapter, &planner, &e.raw) ==
        MRA_ERROR_UNSUPPORTED);  // reached the binding, with the domain it was given
  CHECK(FakePlannerBinding::last_domain == adapter);
  CHECK(p.create(&p, nullptr, "test.dot", &kConfig, adapter, &planner, &e.raw) ==
        MRA_ERROR_NOT_FOUND);
}

TEST_CASE("the scheduler binding calls either reset, with queue info of its own stride", "[sdk]") {
  const auto& s = factory<mra_scheduler_factory>(MRA_SCHEDULER_FACTORY_ID);
  Error e;
  mra_scheduler* by_count = nullptr;
  mra_scheduler* by_info = nullptr;
  REQUIRE(s.create(&s, nullptr, "test.count_reset", &kConfig, 1, &by_count, &e.raw) == MRA_OK);
  REQUIRE(s.create(&s, nullptr, "test.info_reset", &kConfig, 1, &by_info, &e.raw) == MRA_OK);

  // A host of a later minor: each queue info carries a field this plugin does not know.
  struct Later {
    mra_queue_info known;
    uint64_t added;
  };
  Later queues[2] = {{{sizeof(Later), 0, 0, 0, 2.0, "1", "octile"}, 7},
                     {{sizeof(Later), 1, 1, 0, 3.0, "7", "manhattan"}, 7}};
  mra_search_info search{sizeof(mra_search_info), 2, &queues[0].known, 4.0, "optimistic"};
  REQUIRE(by_info->reset(by_info, &search) == MRA_OK);
  CHECK(InfoReset::seen == "1/octile w2; 7/manhattan w3 w2 4 optimistic");
  CHECK(InfoReset::stride == sizeof(mra_queue_info));
  REQUIRE(by_count->reset(by_count, &search) == MRA_OK);
  CHECK(CountReset::last_count == 2u);

  // This header's own stride passes through unchanged.
  mra_queue_info plain[1] = {{sizeof(mra_queue_info), 2, 0, 0, 5.0, "21", "h"}};
  search.queue_count = 1;
  search.queues = plain;
  REQUIRE(by_info->reset(by_info, &search) == MRA_OK);
  CHECK(InfoReset::seen == "21/h w5 w2 4 optimistic");

  // Smaller than ABI 3.0's, or no queues: refused with a message.
  mra_queue_info short_queue = plain[0];
  short_queue.struct_size = 16;
  search.queues = &short_queue;
  CHECK(by_info->reset(by_info, &search) == MRA_ERROR_INVALID_ARGUMENT);
  by_info->last_error(by_info, &e.raw);
  CHECK_THAT(e.text, Catch::Contains("smaller than ABI 3.0's"));
  search.queue_count = 0;
  CHECK(by_count->reset(by_count, &search) == MRA_ERROR_INVALID_ARGUMENT);
  CHECK(by_count->reset(by_count, nullptr) == MRA_ERROR_INVALID_ARGUMENT);
  by_count->destroy(by_count);
  by_info->destroy(by_info);
}
