// OMPL anchors for antnav's car-like plans (issue #36): OMPL 1.5's DubinsStateSpace and
// ReedsSheppStateSpace, lengths without obstacles and planning on antnav's car worlds.
//
//   ompl_anchor lengths PAIRS.csv
//       PAIRS.csv from `cargo run --release --example car_anchor -- pairs ...`: OMPL's
//       distance() against antnav's shortest connection for every pair; where they differ by
//       more than 1e-6 relative, both words integrated here (independently of both
//       libraries) to tell which one is wrong. Prints one JSON object (and the disagreeing
//       pairs, one JSON object each, before it).
//   ompl_anchor plan WORLD.txt PLANNER SECONDS SEED GOAL_YAW|- OUT_PREFIX
//       WORLD.txt from `car_anchor world WORLD.toml`; PLANNER RRTstar | InformedRRTstar |
//       BITstar; GOAL_YAW (radians) for a world whose goal heading is free, `-` to take the
//       world's. One run, one JSON line; the raw and simplified paths written as arcs
//       (`x y yaw curvature length`) to OUT_PREFIX.raw.arcs / OUT_PREFIX.simplified.arcs
//       for antnav's exact check (`car_anchor check`).
//
// The footprint check: the robot's polygon placed at the state's (x, y, yaw), its exact
// distance to each obstacle polygon / circle and to the world's border more than `safety`.
// Motions are checked at states STEP_M = 0.01 m of path length apart (OMPL's
// DiscreteMotionValidator, which interpolates along the Dubins / Reeds-Shepp curve), not
// exactly as antnav does; the dense check and antnav's exact one are reported after.

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <cstdarg>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Clock = std::chrono::steady_clock;

// printf, with every nan or inf written as JSON's null.
static void json_printf(const char *fmt, ...)
{
    va_list ap, aq;
    va_start(ap, fmt);
    va_copy(aq, ap);
    int n = std::vsnprintf(nullptr, 0, fmt, ap);
    va_end(ap);
    std::string buf(size_t(n) + 1, '\0');
    std::vsnprintf(buf.data(), buf.size(), fmt, aq);
    va_end(aq);
    buf.resize(size_t(n));
    static const std::regex bad(R"((^|[^A-Za-z_"])-?(nan|inf)\b)");
    std::fputs(std::regex_replace(buf, bad, "$1null").c_str(), stdout);
}

static double seconds_since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------
// Poses and arcs, integrated here (neither OMPL's nor antnav's code).

struct Pose
{
    double x, y, yaw;
};

static double wrap(double a)
{
    a = std::fmod(a + M_PI, 2.0 * M_PI);
    if (a < 0)
        a += 2.0 * M_PI;
    return a - M_PI;
}

// Drive `s` (signed: < 0 backwards, the heading still the car's) with curvature k.
static Pose drive(Pose p, double k, double s)
{
    if (k == 0.0)
        return {p.x + s * std::cos(p.yaw), p.y + s * std::sin(p.yaw), p.yaw};
    double yaw1 = p.yaw + k * s;
    return {p.x + (std::sin(yaw1) - std::sin(p.yaw)) / k, p.y + (std::cos(p.yaw) - std::cos(yaw1)) / k, yaw1};
}

struct Piece
{
    double k, s;
};

static double end_error(Pose from, const std::vector<Piece> &w, Pose to, double rho)
{
    Pose p = from;
    for (auto &q : w)
        p = drive(p, q.k, q.s);
    return std::hypot(p.x - to.x, p.y - to.y) + rho * std::fabs(wrap(p.yaw - to.yaw));
}

static std::vector<Piece> dubins_word(const ob::DubinsStateSpace::DubinsPath &d, double rho)
{
    std::vector<Piece> w;
    for (int i = 0; i < 3; ++i)
    {
        double k = d.type_[i] == ob::DubinsStateSpace::DUBINS_LEFT ? 1.0 / rho :
                   d.type_[i] == ob::DubinsStateSpace::DUBINS_RIGHT ? -1.0 / rho : 0.0;
        w.push_back({k, d.length_[i] * rho});
    }
    return w;
}

static std::vector<Piece> rs_word(const ob::ReedsSheppStateSpace::ReedsSheppPath &r, double rho)
{
    std::vector<Piece> w;
    for (int i = 0; i < 5; ++i)
    {
        auto t = r.type_[i];
        if (t == ob::ReedsSheppStateSpace::RS_NOP)
            break;
        double k = t == ob::ReedsSheppStateSpace::RS_LEFT ? 1.0 / rho :
                   t == ob::ReedsSheppStateSpace::RS_RIGHT ? -1.0 / rho : 0.0;
        w.push_back({k, r.length_[i] * rho});
    }
    return w;
}

static std::string word_text(const std::vector<Piece> &w)
{
    std::ostringstream o;
    o.precision(9);
    for (size_t i = 0; i < w.size(); ++i)
        o << (i ? ";" : "") << (w[i].k > 0 ? 'L' : w[i].k < 0 ? 'R' : 'S') << w[i].s;
    return o.str();
}

// antnav's word as car_anchor writes it: `L1.5e0;S-2e0;...`.
static std::vector<Piece> parse_word(const std::string &text, double rho)
{
    std::vector<Piece> w;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ';'))
    {
        if (item.empty())
            continue;
        double k = item[0] == 'L' ? 1.0 / rho : item[0] == 'R' ? -1.0 / rho : 0.0;
        w.push_back({k, std::stod(item.substr(1))});
    }
    return w;
}

static void set_se2(ob::State *s, double x, double y, double yaw)
{
    auto *se2 = s->as<ob::SE2StateSpace::StateType>();
    se2->setXY(x, y);
    se2->setYaw(yaw);
}

static Pose pose_of(const ob::State *s)
{
    auto *se2 = s->as<ob::SE2StateSpace::StateType>();
    return {se2->getX(), se2->getY(), se2->getYaw()};
}

// ---------------------------------------------------------------------------------------
// lengths

static std::vector<std::string> split_csv(const std::string &line)
{
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ','))
        out.push_back(f);
    if (!line.empty() && line.back() == ',')
        out.push_back("");
    return out;
}

struct Pair
{
    Pose a, b;
    double rho, dubins_min, dubins_first, rs_min, rs_first;
    std::string dubins_word, rs_word;
    bool edge = false;  // one of car_anchor's edge cases, not a random pair
    std::string kind = "random";
};

static int run_lengths(const char *file)
{
    std::ifstream in(file);
    if (!in)
    {
        std::cerr << "cannot read " << file << "\n";
        return 2;
    }
    std::string line;
    std::getline(in, line);  // header
    std::vector<Pair> pairs;
    while (std::getline(in, line))
    {
        auto f = split_csv(line);
        if (f.size() < 16)
            continue;
        Pair p;
        p.a = {std::stod(f[1]), std::stod(f[2]), std::stod(f[3])};
        p.b = {std::stod(f[4]), std::stod(f[5]), std::stod(f[6])};
        p.rho = std::stod(f[7]);
        p.dubins_min = std::stod(f[8]);
        p.dubins_first = std::stod(f[9]);
        p.dubins_word = f[11];
        p.rs_min = std::stod(f[12]);
        p.rs_first = std::stod(f[13]);
        p.rs_word = f[15];
        if (f.size() > 16)
            p.kind = f[16];
        p.edge = p.kind.rfind("edge", 0) == 0;
        pairs.push_back(p);
    }
    struct Side
    {
        const char *name;
        double max_abs = 0, max_rel = 0, sum_rel = 0;
        int over = 0, antnav_shorter = 0, ompl_shorter = 0, first_not_shortest = 0, antnav_none = 0, compared = 0, over_edge = 0;
        double first_excess_max = 0;
        double ns_per_call = 0;
    } sides[2] = {{"dubins"}, {"reeds_shepp"}};

    for (int side = 0; side < 2; ++side)
    {
        Side &S = sides[side];
        for (size_t i = 0; i < pairs.size(); ++i)
        {
            const Pair &p = pairs[i];
            ob::StateSpacePtr space;
            if (side == 0)
                space = std::make_shared<ob::DubinsStateSpace>(p.rho);
            else
                space = std::make_shared<ob::ReedsSheppStateSpace>(p.rho);
            ob::State *s0 = space->allocState(), *s1 = space->allocState();
            set_se2(s0, p.a.x, p.a.y, p.a.yaw);
            set_se2(s1, p.b.x, p.b.y, p.b.yaw);
            double o = space->distance(s0, s1);
            double a = side == 0 ? p.dubins_min : p.rs_min;
            double first = side == 0 ? p.dubins_first : p.rs_first;
            double d = std::fabs(o - a);
            double rel = d / std::max(std::max(o, a), 1e-12 * p.rho);
            if (std::isnan(a))
                ++S.antnav_none;  // antnav returned no connection
            else if (!p.edge)  // the statistics: the random pairs'
            {
                S.max_abs = std::max(S.max_abs, d);
                S.max_rel = std::max(S.max_rel, rel);
                S.sum_rel += rel;
                ++S.compared;
            }
            if (!p.edge && first > a * (1 + 1e-12))
            {
                ++S.first_not_shortest;
                S.first_excess_max = std::max(S.first_excess_max, (first - a) / a);
            }
            if (!(rel <= 1e-6))
            {
                ++(p.edge ? S.over_edge : S.over);
                if (a < o)
                    ++S.antnav_shorter;
                else if (o < a)
                    ++S.ompl_shorter;
                std::vector<Piece> ow = side == 0 ?
                    dubins_word(space->as<ob::DubinsStateSpace>()->dubins(s0, s1), p.rho) :
                    rs_word(space->as<ob::ReedsSheppStateSpace>()->reedsShepp(s0, s1), p.rho);
                auto aw = parse_word(side == 0 ? p.dubins_word : p.rs_word, p.rho);
                json_printf("{\"disagree\": \"%s\", \"kind\": \"%s\", \"pair\": %zu, \"from\": [%.17g, %.17g, %.17g], \"to\": [%.17g, %.17g, %.17g], "
                            "\"rho\": %.17g, \"ompl\": %.12g, \"antnav\": %.12g, \"rel\": %.3e, "
                            "\"ompl_word\": \"%s\", \"ompl_word_end_error\": %.3e, "
                            "\"antnav_word\": \"%s\", \"antnav_word_end_error\": %.3e}\n",
                            S.name, p.kind.c_str(), i, p.a.x, p.a.y, p.a.yaw, p.b.x, p.b.y, p.b.yaw, p.rho, o, a, rel,
                            word_text(ow).c_str(), end_error(p.a, ow, p.b, p.rho), word_text(aw).c_str(),
                            aw.empty() ? NAN : end_error(p.a, aw, p.b, p.rho));
            }
            space->freeState(s0);
            space->freeState(s1);
        }
        // Time per distance() call: the spaces and states built first (for the first 1000
        // pairs: OMPL keeps a registry of the live spaces that slows with their number),
        // every pair repeated.
        std::vector<ob::StateSpacePtr> spaces;
        std::vector<ob::State *> st;
        const size_t timed = std::min<size_t>(pairs.size(), 1000);
        for (size_t i = 0; i < timed; ++i)
        {
            const Pair &p = pairs[i];
            ob::StateSpacePtr space;
            if (side == 0)
                space = std::make_shared<ob::DubinsStateSpace>(p.rho);
            else
                space = std::make_shared<ob::ReedsSheppStateSpace>(p.rho);
            ob::State *s0 = space->allocState(), *s1 = space->allocState();
            set_se2(s0, p.a.x, p.a.y, p.a.yaw);
            set_se2(s1, p.b.x, p.b.y, p.b.yaw);
            spaces.push_back(space);
            st.push_back(s0);
            st.push_back(s1);
        }
        // The fastest of ROUNDS rounds of 20 000 calls (the machine may be shared).
        const int ROUNDS = 5;
        size_t reps = std::max<size_t>(1, 20000 / std::max<size_t>(1, timed));
        volatile double sink = 0;
        S.ns_per_call = INFINITY;
        for (int round = 0; round < ROUNDS; ++round)
        {
            auto t0 = Clock::now();
            for (size_t r = 0; r < reps; ++r)
                for (size_t i = 0; i < timed; ++i)
                    sink = sink + spaces[i]->distance(st[2 * i], st[2 * i + 1]);
            S.ns_per_call = std::min(S.ns_per_call, seconds_since(t0) * 1e9 / double(reps * timed));
        }
        for (size_t i = 0; i < timed; ++i)
        {
            spaces[i]->freeState(st[2 * i]);
            spaces[i]->freeState(st[2 * i + 1]);
        }
    }
    size_t edges = std::count_if(pairs.begin(), pairs.end(), [](const Pair &p) { return p.edge; });
    std::printf("{\"pairs\": %zu, \"random\": %zu, \"edge\": %zu", pairs.size(), pairs.size() - edges, edges);
    for (auto &S : sides)
        json_printf(", \"%s\": {\"max_abs\": %.3e, \"max_rel\": %.3e, \"mean_rel\": %.3e, \"over_1e-6\": %d, \"edge_over_1e-6\": %d, "
                    "\"antnav_shorter\": %d, \"ompl_shorter\": %d, \"antnav_first_not_shortest\": %d, "
                    "\"antnav_first_excess_max_rel\": %.4f, \"antnav_none\": %d, \"ompl_ns_per_call\": %.1f}",
                    S.name, S.max_abs, S.max_rel, S.sum_rel / std::max(1, S.compared), S.over, S.over_edge, S.antnav_shorter,
                    S.ompl_shorter, S.first_not_shortest, S.first_excess_max, S.antnav_none, S.ns_per_call);
    std::printf("}\n");
    return 0;
}

// ---------------------------------------------------------------------------------------
// The world and the footprint check.

struct P
{
    double x, y;
};

static double cross(P o, P a, P b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

static double seg_point(P a, P b, P p)
{
    double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y);
}

static bool on_seg(P a, P b, P p)
{
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
           p.y <= std::max(a.y, b.y);
}

static bool segs_meet(P a, P b, P c, P d)
{
    double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
        return true;
    return (d1 == 0 && on_seg(c, d, a)) || (d2 == 0 && on_seg(c, d, b)) || (d3 == 0 && on_seg(a, b, c)) ||
           (d4 == 0 && on_seg(a, b, d));
}

static bool inside(const std::vector<P> &poly, P p)
{
    bool in = false;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
        if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
            p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
            in = !in;
    return in;
}

// Distance between two simple polygons, 0 where they meet.
static double poly_poly(const std::vector<P> &a, const std::vector<P> &b)
{
    size_t n = a.size(), m = b.size();
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < m; ++j)
            if (segs_meet(a[i], a[(i + 1) % n], b[j], b[(j + 1) % m]))
                return 0.0;
    if (inside(b, a[0]) || inside(a, b[0]))
        return 0.0;
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < m; ++j)
        {
            d = std::min(d, seg_point(b[j], b[(j + 1) % m], a[i]));
            d = std::min(d, seg_point(a[i], a[(i + 1) % n], b[j]));
        }
    return d;
}

static double poly_point(const std::vector<P> &a, P p)
{
    if (inside(a, p))
        return 0.0;
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < a.size(); ++i)
        d = std::min(d, seg_point(a[i], a[(i + 1) % a.size()], p));
    return d;
}

struct Circle
{
    P c;
    double r;
};

struct World
{
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    Pose start{}, goal{};
    bool goal_free = false;
    double rho = 1, safety = 0;
    bool reverse = false;
    std::vector<P> footprint;
    double reach = 0;  // farthest footprint corner from the origin
    std::vector<std::vector<P>> polys;
    std::vector<P> poly_center;
    std::vector<double> poly_radius;
    std::vector<Circle> circles;

    // The footprint's distance to the nearest obstacle or the border (0 where it meets one;
    // negative where a corner is outside the box).
    double clearance(double x, double y, double yaw, double enough = -INFINITY) const
    {
        double c = std::cos(yaw), s = std::sin(yaw);
        std::vector<P> fp(footprint.size());
        double d = INFINITY;
        for (size_t i = 0; i < footprint.size(); ++i)
        {
            fp[i] = {x + c * footprint[i].x - s * footprint[i].y, y + s * footprint[i].x + c * footprint[i].y};
            d = std::min({d, fp[i].x - x0, x1 - fp[i].x, fp[i].y - y0, y1 - fp[i].y});
        }
        if (d <= enough)
            return d;
        for (size_t k = 0; k < polys.size(); ++k)
        {
            // The bounding discs first: a polygon whose disc is far enough is far enough.
            double lower = std::hypot(poly_center[k].x - x, poly_center[k].y - y) - poly_radius[k] - reach;
            if (lower > d)
                continue;
            d = std::min(d, poly_poly(fp, polys[k]));
            if (d <= enough)
                return d;
        }
        for (auto &ci : circles)
        {
            d = std::min(d, poly_point(fp, ci.c) - ci.r);
            if (d <= enough)
                return d;
        }
        return d;
    }
};

static World read_world(const char *file)
{
    std::ifstream in(file);
    if (!in)
        throw std::runtime_error(std::string("cannot read ") + file);
    World w;
    std::string line;
    auto read_points = [](std::istringstream &ss) {
        size_t n;
        ss >> n;
        std::vector<P> pts(n);
        for (auto &p : pts)
            ss >> p.x >> p.y;
        return pts;
    };
    while (std::getline(in, line))
    {
        std::istringstream ss(line);
        std::string key;
        ss >> key;
        if (key == "bounds")
            ss >> w.x0 >> w.y0 >> w.x1 >> w.y1;
        else if (key == "start")
            ss >> w.start.x >> w.start.y >> w.start.yaw;
        else if (key == "goal")
        {
            std::string yaw;
            ss >> w.goal.x >> w.goal.y >> yaw;
            w.goal_free = yaw == "free";
            w.goal.yaw = w.goal_free ? 0.0 : std::stod(yaw);
        }
        else if (key == "radius")
            ss >> w.rho;
        else if (key == "reverse")
        {
            int r;
            ss >> r;
            w.reverse = r != 0;
        }
        else if (key == "safety")
            ss >> w.safety;
        else if (key == "footprint")
            w.footprint = read_points(ss);
        else if (key == "disc")
            throw std::runtime_error("a disc robot: only footprints are supported here");
        else if (key == "polygon")
        {
            auto pts = read_points(ss);
            P c{0, 0};
            for (auto &p : pts)
                c = {c.x + p.x / pts.size(), c.y + p.y / pts.size()};
            double r = 0;
            for (auto &p : pts)
                r = std::max(r, std::hypot(p.x - c.x, p.y - c.y));
            w.polys.push_back(pts);
            w.poly_center.push_back(c);
            w.poly_radius.push_back(r);
        }
        else if (key == "circle")
        {
            Circle c;
            ss >> c.c.x >> c.c.y >> c.r;
            w.circles.push_back(c);
        }
    }
    for (auto &p : w.footprint)
        w.reach = std::max(w.reach, std::hypot(p.x, p.y));
    return w;
}

// ---------------------------------------------------------------------------------------
// plan

static constexpr double STEP_M = 0.01;    // motion checking: states this far apart (path length)
static constexpr double DENSE_M = 0.001;  // the after-the-fact dense check

// The path's pieces as arcs, from the state space's own shortest words between its states.
static std::vector<std::pair<Pose, Piece>> arcs_of(const og::PathGeometric &path, const ob::StateSpacePtr &space,
                                                   const World &w)
{
    std::vector<std::pair<Pose, Piece>> out;
    for (size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const ob::State *a = path.getState(i), *b = path.getState(i + 1);
        std::vector<Piece> word = w.reverse ?
            rs_word(space->as<ob::ReedsSheppStateSpace>()->reedsShepp(a, b), w.rho) :
            dubins_word(space->as<ob::DubinsStateSpace>()->dubins(a, b), w.rho);
        Pose p = pose_of(a);
        for (auto &q : word)
        {
            if (std::fabs(q.s) <= 1e-12)
                continue;
            out.push_back({p, q});
            p = drive(p, q.k, q.s);
        }
    }
    return out;
}

struct PathStats
{
    double length = NAN, dense_clearance = NAN;
    size_t states = 0;
    int cusps = 0;
    bool valid = false;
};

static PathStats stats_of(og::PathGeometric &path, const ob::SpaceInformationPtr &si, const World &w,
                          const std::string &arcs_file)
{
    PathStats st;
    st.length = path.length();
    st.states = path.getStateCount();
    st.valid = path.check();
    auto arcs = arcs_of(path, si->getStateSpace(), w);
    double clear = INFINITY;
    int last_sign = 0;
    std::ofstream out(arcs_file);
    out.precision(17);
    for (auto &[p, q] : arcs)
    {
        out << p.x << " " << p.y << " " << p.yaw << " " << q.k << " " << q.s << "\n";
        int sign = q.s > 0 ? 1 : -1;
        if (last_sign != 0 && sign != last_sign)
            ++st.cusps;
        last_sign = sign;
        int n = std::max(1, int(std::ceil(std::fabs(q.s) / DENSE_M)));
        for (int k = 0; k <= n; ++k)
        {
            Pose r = drive(p, q.k, q.s * k / n);
            clear = std::min(clear, w.clearance(r.x, r.y, r.yaw));
        }
    }
    st.dense_clearance = clear;
    return st;
}

// Debian's libompl 1.5.2 is built with its assertions on, and DubinsStateSpace's dubinsLSL
// (and the like) assert their own solution to 1e-6: a near-degenerate pair of states aborts
// the process. A plan run that aborts says so on stdout (one JSON line) instead of nothing.
static char abort_line[512];

static void on_abort(int)
{
    ssize_t r = write(1, abort_line, std::strlen(abort_line));
    (void)r;
    _exit(3);
}

static int run_plan(int argc, char **argv)
{
    World w = read_world(argv[2]);
    std::string planner_name = argv[3];
    double seconds = std::stod(argv[4]);
    unsigned long seed = std::stoul(argv[5]);
    std::string goal_yaw = argv[6];
    std::string prefix = argv[7];
    ompl::RNG::setSeed(seed);
    std::snprintf(abort_line, sizeof abort_line,
                  "\n{\"planner\": \"%s\", \"space\": \"%s\", \"rho\": %.6f, \"seconds\": %g, \"seed\": %lu, "
                  "\"status\": \"aborted (an OMPL assertion)\"}\n",
                  planner_name.c_str(), w.reverse ? "reeds_shepp" : "dubins", w.rho, seconds, seed);
    std::signal(SIGABRT, on_abort);
    if (goal_yaw != "-")
        w.goal.yaw = std::stod(goal_yaw), w.goal_free = false;
    if (w.goal_free)
        throw std::runtime_error("the world's goal heading is free: give one");

    ob::StateSpacePtr space;
    if (w.reverse)
        space = std::make_shared<ob::ReedsSheppStateSpace>(w.rho);
    else
        space = std::make_shared<ob::DubinsStateSpace>(w.rho);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, w.x0);
    bounds.setHigh(0, w.x1);
    bounds.setLow(1, w.y0);
    bounds.setHigh(1, w.y1);
    space->as<ob::SE2StateSpace>()->setBounds(bounds);

    auto si = std::make_shared<ob::SpaceInformation>(space);
    const World *wp = &w;
    si->setStateValidityChecker([wp](const ob::State *s) {
        Pose p = pose_of(s);
        return wp->clearance(p.x, p.y, p.yaw, wp->safety) > wp->safety;
    });
    // DiscreteMotionValidator (the default): states along the space's interpolation,
    // STEP_M apart in the space's distance (metres of path).
    si->setStateValidityCheckingResolution(STEP_M / space->getMaximumExtent());
    si->setup();

    ob::ScopedState<> start(space), goal(space);
    set_se2(start.get(), w.start.x, w.start.y, w.start.yaw);
    set_se2(goal.get(), w.goal.x, w.goal.y, w.goal.yaw);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal, 1e-3);
    auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    pdef->setOptimizationObjective(obj);

    double first_s = NAN, first_cost = NAN;
    auto t0 = Clock::now();
    pdef->setIntermediateSolutionCallback(
        [&](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost &c) {
            if (std::isnan(first_s))
            {
                first_s = seconds_since(t0);
                first_cost = c.value();
            }
        });

    ob::PlannerPtr planner;
    if (planner_name == "RRTstar")
        planner = std::make_shared<og::RRTstar>(si);
    else if (planner_name == "InformedRRTstar")
        planner = std::make_shared<og::InformedRRTstar>(si);
    else if (planner_name == "BITstar")
        planner = std::make_shared<og::BITstar>(si);
    else
        throw std::runtime_error("unknown planner " + planner_name);
    planner->setProblemDefinition(pdef);
    planner->setup();
    bool start_valid = si->isValid(start.get()), goal_valid = si->isValid(goal.get());

    t0 = Clock::now();
    ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(seconds));
    double solve_s = seconds_since(t0);
    bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;

    json_printf("{\"planner\": \"%s\", \"space\": \"%s\", \"rho\": %.6f, \"seconds\": %g, \"seed\": %lu, "
                "\"goal\": [%.6f, %.6f, %.6f], \"start_valid\": %s, \"goal_valid\": %s, \"status\": \"%s\", "
                "\"solve_s\": %.4f",
                planner_name.c_str(), w.reverse ? "reeds_shepp" : "dubins", w.rho, seconds, seed, w.goal.x, w.goal.y,
                w.goal.yaw, start_valid ? "true" : "false", goal_valid ? "true" : "false", status.asString().c_str(),
                solve_s);
    if (exact)
    {
        auto raw = *pdef->getSolutionPath()->as<og::PathGeometric>();
        og::PathGeometric simp(raw);
        PathStats rs = stats_of(raw, si, w, prefix + ".raw.arcs");
        og::PathSimplifier simplifier(si, pdef->getGoal(), obj);
        auto ts = Clock::now();
        simplifier.simplifyMax(simp);
        double simplify_s = seconds_since(ts);
        PathStats ss = stats_of(simp, si, w, prefix + ".simplified.arcs");
        Pose end = pose_of(simp.getState(simp.getStateCount() - 1));
        json_printf(", \"first_s\": %.4f, \"first_length\": %.4f, \"raw_length\": %.4f, \"raw_states\": %zu, "
                    "\"raw_valid\": %s, \"raw_dense_clearance\": %.4f, \"raw_cusps\": %d, "
                    "\"simplified_length\": %.4f, \"simplified_states\": %zu, \"simplified_valid\": %s, "
                    "\"simplified_dense_clearance\": %.4f, \"simplified_cusps\": %d, \"simplify_s\": %.4f, "
                    "\"end\": [%.6f, %.6f, %.6f]",
                    first_s, first_cost, rs.length, rs.states, rs.valid ? "true" : "false", rs.dense_clearance,
                    rs.cusps, ss.length, ss.states, ss.valid ? "true" : "false", ss.dense_clearance, ss.cusps,
                    simplify_s, end.x, end.y, end.yaw);
    }
    std::printf("}\n");
    return 0;
}

int main(int argc, char **argv)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try
    {
        std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "lengths" && argc == 3)
            return run_lengths(argv[2]);
        if (mode == "plan" && argc == 8)
            return run_plan(argc, argv);
    }
    catch (const std::exception &e)
    {
        std::cerr << "ompl_anchor: " << e.what() << "\n";
        return 1;
    }
    std::cerr << "usage: ompl_anchor lengths PAIRS.csv\n"
                 "       ompl_anchor plan WORLD.txt RRTstar|InformedRRTstar|BITstar SECONDS SEED GOAL_YAW|- OUT_PREFIX\n";
    return 2;
}
