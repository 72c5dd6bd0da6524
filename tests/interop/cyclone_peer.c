/* react_cyclone_peer: a third-party client of the REACT topics, written against Eclipse Cyclone
 * DDS's C API with the types Debian's idlc generates from idl/ at build time. It shares no code
 * with the fleet: what it reads and writes crossing between it and the Fast DDS processes shows
 * that another DDS implementation can use the topics (tests/interop/interop_test.cpp).
 *
 *   react_cyclone_peer read TOPIC [--count N] [--seconds S] [--domain ID]
 *   react_cyclone_peer write-obstacles [--rounds N] [--malformed] [--domain ID]
 *
 * Output on stdout, one line each: "ready" once its entities exist, then for `read` every sample
 * as one JSON object with the IDL's field names, for `write-obstacles` "wrote {JSON}" per
 * well-formed sample and "wrote malformed REASON seq N" per malformed one. */

#include <dds/dds.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "formation.h"
#include "obstacles.h"
#include "robot_state.h"
#include "trajectory.h"

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int signal_number) {
  (void)signal_number;
  g_stop = 1;
}

static int usage(FILE* out) {
  fputs(
      "usage: react_cyclone_peer read TOPIC [--count N] [--seconds S] [--domain ID]\n"
      "       react_cyclone_peer write-obstacles [--rounds N] [--malformed] [--domain ID]\n"
      "  read             print each sample of TOPIC as a JSON line (IDL field names) until N\n"
      "                   samples (default 10) or S seconds (default 30); exit 0 if N came\n"
      "                   TOPIC: react/robot_state, react/formation, react/trajectory,\n"
      "                   react/obstacles (each with the QoS of docs/messages.md)\n"
      "  write-obstacles  write react/obstacles at 20 Hz, N rounds (default: until SIGINT or\n"
      "                   SIGTERM); each round one well-formed sample and, with --malformed,\n"
      "                   one sample of each kind the fleet must reject\n"
      "  --domain ID      DDS domain (default: REACT_DOMAIN_ID, else 0)\n",
      out);
  return out == stdout ? 0 : 2;
}

static bool parse_long(const char* text, long min, long max, long* value) {
  char* end = NULL;
  errno = 0;
  const long parsed = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || parsed < min || parsed > max) return false;
  *value = parsed;
  return true;
}

/* --- JSON output: doubles with 17 significant digits, so they read back to the same bits. */

static void put_double(double value) {
  if (isfinite(value)) {
    printf("%.17g", value);
  } else {
    fputs("null", stdout);
  }
}

static void put_vector(const react_msg_Vector2* v) {
  putchar('[');
  put_double(v->x);
  putchar(',');
  put_double(v->y);
  putchar(']');
}

static void print_robot_state(const react_msg_RobotState* s) {
  printf("{\"robot_id\":%" PRIu32 ",\"seq\":%" PRIu64 ",\"stamp_ns\":%" PRId64 ",\"pose\":{\"x\":",
         s->robot_id, s->seq, s->stamp_ns);
  put_double(s->pose.x);
  fputs(",\"y\":", stdout);
  put_double(s->pose.y);
  fputs(",\"theta\":", stdout);
  put_double(s->pose.theta);
  fputs("},\"speed\":", stdout);
  put_double(s->speed);
  fputs(",\"acceleration\":", stdout);
  put_double(s->acceleration);
  fputs(",\"steering\":", stdout);
  put_double(s->steering);
  puts("}");
}

static void print_formation(const react_msg_Formation* f) {
  printf("{\"formation_id\":%" PRIu32 ",\"stamp_ns\":%" PRId64 ",\"columns\":%u,\"slots\":[",
         f->formation_id, f->stamp_ns, (unsigned)f->columns);
  for (uint32_t i = 0; i < f->slots._length; ++i) {
    printf("%s{\"robot_id\":%" PRIu32 ",\"offset\":", i == 0 ? "" : ",",
           f->slots._buffer[i].robot_id);
    put_vector(&f->slots._buffer[i].offset);
    putchar('}');
  }
  printf("],\"reference_path\":[");
  for (uint32_t i = 0; i < f->reference_path._length; ++i) {
    if (i > 0) putchar(',');
    put_vector(&f->reference_path._buffer[i]);
  }
  fputs("],\"reference_speed\":", stdout);
  put_double(f->reference_speed);
  printf(",\"reference_time_ns\":%" PRId64 ",\"reference_arc_length\":", f->reference_time_ns);
  put_double(f->reference_arc_length);
  fputs(",\"seed_step_s\":", stdout);
  put_double(f->seed_step_s);
  printf(",\"seed_paths\":[");
  for (uint32_t i = 0; i < f->seed_paths._length; ++i) {
    printf("%s{\"robot_id\":%" PRIu32 ",\"waypoints\":%" PRIu32 "}", i == 0 ? "" : ",",
           f->seed_paths._buffer[i].robot_id, f->seed_paths._buffer[i].waypoints._length);
  }
  puts("]}");
}

static void print_trajectory(const react_msg_Trajectory* t) {
  printf("{\"robot_id\":%" PRIu32 ",\"seq\":%" PRIu64 ",\"stamp_ns\":%" PRId64
         ",\"start_time_ns\":%" PRId64 ",\"formation_id\":%" PRIu32 ",\"durations\":[",
         t->robot_id, t->seq, t->stamp_ns, t->start_time_ns, t->formation_id);
  for (uint32_t i = 0; i < t->durations._length; ++i) {
    if (i > 0) putchar(',');
    put_double(t->durations._buffer[i]);
  }
  fputs("],\"coefficients\":[", stdout);
  for (uint32_t i = 0; i < t->coefficients._length; ++i) {
    if (i > 0) putchar(',');
    put_double(t->coefficients._buffer[i]);
  }
  puts("]}");
}

static void put_obstacles(const react_msg_TrackedObstacles* o) {
  printf("{\"seq\":%" PRIu64 ",\"stamp_ns\":%" PRId64 ",\"obstacles\":[", o->seq, o->stamp_ns);
  for (uint32_t i = 0; i < o->obstacles._length; ++i) {
    const react_msg_TrackedObstacle* t = &o->obstacles._buffer[i];
    printf("%s{\"id\":%" PRIu32 ",\"position\":", i == 0 ? "" : ",", t->id);
    put_vector(&t->position);
    fputs(",\"velocity\":", stdout);
    put_vector(&t->velocity);
    fputs(",\"radius\":", stdout);
    put_double(t->radius);
    putchar('}');
  }
  fputs("]}", stdout);
}

static void print_obstacles(const react_msg_TrackedObstacles* o) {
  put_obstacles(o);
  putchar('\n');
}

/* --- Topics: name, type, QoS (docs/messages.md) and how to print a sample. */

struct topic {
  const char* name;
  const dds_topic_descriptor_t* descriptor;
  bool reliable_transient_local;
  void (*print)(const void* sample);
};

static void print_robot_state_any(const void* s) { print_robot_state(s); }
static void print_formation_any(const void* s) { print_formation(s); }
static void print_trajectory_any(const void* s) { print_trajectory(s); }
static void print_obstacles_any(const void* s) { print_obstacles(s); }

static const struct topic kTopics[] = {
    {"react/robot_state", &react_msg_RobotState_desc, false, print_robot_state_any},
    {"react/formation", &react_msg_Formation_desc, true, print_formation_any},
    {"react/trajectory", &react_msg_Trajectory_desc, false, print_trajectory_any},
    {"react/obstacles", &react_msg_TrackedObstacles_desc, false, print_obstacles_any},
};

static const struct topic* find_topic(const char* name) {
  for (size_t i = 0; i < sizeof kTopics / sizeof kTopics[0]; ++i) {
    if (strcmp(kTopics[i].name, name) == 0) return &kTopics[i];
  }
  return NULL;
}

/* Keep-last 1 as the fleet's topics; reliable and transient-local where the topic is (so a late
 * reader gets the current formation), else best-effort. */
static dds_qos_t* topic_qos(const struct topic* topic) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  if (topic->reliable_transient_local) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  return qos;
}

static dds_entity_t create_participant(long domain) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_entity_name(qos, "react_cyclone_peer");
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, qos, NULL);
  dds_delete_qos(qos);
  if (participant < 0) {
    fprintf(stderr, "react_cyclone_peer: cannot create a participant on domain %ld: %s\n", domain,
            dds_strretcode(participant));
  }
  return participant;
}

/* A participant on `domain` with one reader (or writer) of `topic`, with topic_qos(); prints
 * "ready" once they exist. Returns the endpoint, or a negative code after saying why (and then
 * nothing is left to delete). */
static dds_entity_t create_endpoint(long domain, const struct topic* topic, bool writer,
                                    dds_entity_t* participant) {
  *participant = create_participant(domain);
  if (*participant < 0) return *participant;
  dds_qos_t* qos = topic_qos(topic);
  const dds_entity_t dds_topic =
      dds_create_topic(*participant, topic->descriptor, topic->name, NULL, NULL);
  dds_entity_t endpoint = dds_topic;
  if (dds_topic >= 0) {
    endpoint = writer ? dds_create_writer(*participant, dds_topic, qos, NULL)
                      : dds_create_reader(*participant, dds_topic, qos, NULL);
  }
  dds_delete_qos(qos);
  if (endpoint < 0) {
    fprintf(stderr, "react_cyclone_peer: cannot create a %s of %s: %s\n",
            writer ? "writer" : "reader", topic->name, dds_strretcode(endpoint));
    dds_delete(*participant);
    return endpoint;
  }
  puts("ready");
  fflush(stdout);
  return endpoint;
}

static int run_read(long domain, const struct topic* topic, long count, long seconds) {
  dds_entity_t participant = 0;
  const dds_entity_t reader = create_endpoint(domain, topic, false, &participant);
  if (reader < 0) return 1;

  const dds_entity_t waitset = dds_create_waitset(participant);
  const dds_entity_t readable = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(waitset, readable, reader);
  const dds_time_t deadline = dds_time() + DDS_SECS(seconds);
  long printed = 0;
  while (!g_stop && printed < count && dds_time() < deadline) {
    dds_waitset_wait_until(
        waitset, NULL, 0,
        deadline < dds_time() + DDS_MSECS(100) ? deadline : dds_time() + DDS_MSECS(100));
    void* samples[1] = {NULL};
    dds_sample_info_t infos[1];
    for (int n; printed < count && (n = dds_take(reader, samples, infos, 1, 1)) > 0;) {
      if (infos[0].valid_data) {
        topic->print(samples[0]);
        fflush(stdout);
        ++printed;
      }
      dds_return_loan(reader, samples, n);
    }
  }
  dds_delete(participant);
  if (printed < count) {
    fprintf(stderr, "react_cyclone_peer: %ld of %ld samples of %s\n", printed, count, topic->name);
    return 1;
  }
  return 0;
}

/* --- write-obstacles: round r writes a well-formed sample (seq 10 r) and, with --malformed, one
 * sample for each rule of docs/messages.md it breaks, each valid but for that rule (seq 10 r + 1
 * to 3, and 5 for the out-of-order one). */

enum { kObstacles = 2 };

static void well_formed(long round, react_msg_TrackedObstacles* sample,
                        react_msg_TrackedObstacle* buffer) {
  memset(sample, 0, sizeof *sample);
  sample->seq = (uint64_t)(10 * round);
  sample->stamp_ns = (int64_t)round * 50000000;
  for (uint32_t i = 0; i < kObstacles; ++i) {
    buffer[i].id = i + 1;
    buffer[i].position.x = 1.25 * (double)i + 0.001 * (double)round;
    buffer[i].position.y = -0.5 + 0.1 * (double)i;
    buffer[i].velocity.x = 0.3;
    buffer[i].velocity.y = -0.05 * (double)i;
    buffer[i].radius = 0.15 + 0.05 * (double)i;
  }
  sample->obstacles._length = kObstacles;
  sample->obstacles._maximum = kObstacles;
  sample->obstacles._buffer = buffer;
  sample->obstacles._release = false;
}

static bool write_sample(dds_entity_t writer, const react_msg_TrackedObstacles* sample) {
  const dds_return_t rc = dds_write(writer, sample);
  if (rc != DDS_RETCODE_OK) {
    fprintf(stderr, "react_cyclone_peer: write failed: %s\n", dds_strretcode(rc));
    return false;
  }
  return true;
}

static bool write_malformed(dds_entity_t writer, long round, const char* reason) {
  react_msg_TrackedObstacles sample;
  react_msg_TrackedObstacle buffer[kObstacles];
  well_formed(round, &sample, buffer);
  if (strcmp(reason, "non-finite number") == 0) {
    sample.seq += 1;
    buffer[1].position.x = NAN;
  } else if (strcmp(reason, "out of range") == 0) {
    sample.seq += 2;
    buffer[0].radius = 0.0;
  } else if (strcmp(reason, "duplicate id") == 0) {
    sample.seq += 3;
    buffer[1].id = buffer[0].id;
  } else { /* out-of-order sequence number: below every well-formed one (10, 20, ...) */
    sample.seq = 5;
  }
  if (!write_sample(writer, &sample)) return false;
  printf("wrote malformed %s seq %" PRIu64 "\n", reason, sample.seq);
  return true;
}

static int run_write_obstacles(long domain, long rounds, bool malformed) {
  static const char* const kMalformed[] = {"non-finite number", "out of range", "duplicate id",
                                           "out-of-order sequence number"};
  dds_entity_t participant = 0;
  const dds_entity_t writer =
      create_endpoint(domain, find_topic("react/obstacles"), true, &participant);
  if (writer < 0) return 1;

  int status = 0;
  for (long round = 1; !g_stop && (rounds == 0 || round <= rounds); ++round) {
    react_msg_TrackedObstacles sample;
    react_msg_TrackedObstacle buffer[kObstacles];
    well_formed(round, &sample, buffer);
    if (!write_sample(writer, &sample)) {
      status = 1;
      break;
    }
    fputs("wrote ", stdout);
    print_obstacles(&sample);
    for (size_t i = 0; malformed && i < sizeof kMalformed / sizeof kMalformed[0]; ++i) {
      if (!write_malformed(writer, round, kMalformed[i])) status = 1;
    }
    fflush(stdout);
    dds_sleepfor(DDS_MSECS(50));
  }
  dds_delete(participant);
  return status;
}

int main(int argc, char** argv) {
  if (argc < 2) return usage(stderr);
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) return usage(stdout);
  const bool read = strcmp(argv[1], "read") == 0;
  if (!read && strcmp(argv[1], "write-obstacles") != 0) {
    fprintf(stderr, "react_cyclone_peer: unknown command '%s'\n", argv[1]);
    return usage(stderr);
  }
  long domain = -1, count = 10, seconds = 30, rounds = 0;
  bool malformed = false;
  const struct topic* topic = NULL;
  int i = 2;
  if (read) {
    if (argc < 3 || (topic = find_topic(argv[2])) == NULL) {
      fprintf(stderr, "react_cyclone_peer: read: unknown or missing topic '%s'\n",
              argc < 3 ? "" : argv[2]);
      return usage(stderr);
    }
    i = 3;
  }
  for (; i < argc; ++i) {
    const char* option = argv[i];
    if (!read && strcmp(option, "--malformed") == 0) {
      malformed = true;
      continue;
    }
    long* target = NULL;
    long min = 1, max = 1000000;
    if (strcmp(option, "--domain") == 0) {
      target = &domain;
      min = 0;
      max = 232;
    } else if (read && strcmp(option, "--count") == 0) {
      target = &count;
    } else if (read && strcmp(option, "--seconds") == 0) {
      target = &seconds;
      max = 86400;
    } else if (!read && strcmp(option, "--rounds") == 0) {
      target = &rounds;
    } else {
      fprintf(stderr, "react_cyclone_peer: unknown option '%s' for %s\n", option, argv[1]);
      return usage(stderr);
    }
    if (i + 1 >= argc || !parse_long(argv[i + 1], min, max, target)) {
      fprintf(stderr, "react_cyclone_peer: %s: wants an integer in %ld..%ld\n", option, min, max);
      return 2;
    }
    ++i;
  }
  const char* environment = getenv("REACT_DOMAIN_ID");
  if (domain < 0 && environment != NULL && *environment != '\0' &&
      !parse_long(environment, 0, 232, &domain)) {
    fprintf(stderr, "react_cyclone_peer: REACT_DOMAIN_ID: must be an integer in 0..232, got '%s'\n",
            environment);
    return 2;
  }
  if (domain < 0) domain = 0;
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  return read ? run_read(domain, topic, count, seconds)
              : run_write_obstacles(domain, rounds, malformed);
}
