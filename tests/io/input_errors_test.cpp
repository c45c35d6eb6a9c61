// Bad input: each case must give one line naming the file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;
namespace fs = std::filesystem;

namespace {

const char* good_scenario = R"([ship]
hull = "HULL"
[ice]
thickness = 0.040
flexural_strength = 31.5e3
[manoeuvre]
type = "straight"
speed = 0.3
duration = 40.0
[simulation]
dt = 0.01
)";

using test::write_temp;

std::string with_hull(std::string s) {
    const std::string hull = test::source_path("hulls/terry_fox_model.toml");
    s.replace(s.find("HULL"), 4, hull);
    return s;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    const auto i = s.find(from);
    EXPECT_NE(i, std::string::npos) << from;
    if (i != std::string::npos) s.replace(i, from.size(), to);
    return s;
}

struct bad_case {
    const char* what;
    std::string content;
    std::string expect;  // substring of the message after "FILE:"
};

}  // namespace

TEST(InputErrors, GoodScenarioLoads) {
    const std::string p = write_temp("ihi_good.toml", with_hull(good_scenario));
    EXPECT_NO_THROW(load_scenario(p));
}

TEST(InputErrors, ScenarioCasesNameFileLineAndKey) {
    const std::string g = with_hull(good_scenario);
    const std::vector<bad_case> cases{
        {"missing key", replace(g, "duration = 40.0\n", ""), ":6:1: manoeuvre.duration: missing required key"},
        {"unknown key", replace(g, "thickness = 0.040", "thicknes = 0.040"),
         ":4:1: ice.thicknes: unknown key (allowed: condition, crushing_strength, density, elastic_modulus, "
         "flexural_strength, friction, open_water, poisson, preset, shear_strength, thickness, water_density)"},
        {"negative thickness", replace(g, "thickness = 0.040", "thickness = -0.040"),
         ":4:13: ice.thickness: -0.04 is out of range (allowed: (0, 5])"},
        {"nan", replace(g, "flexural_strength = 31.5e3", "flexural_strength = nan"),
         ":5:21: ice.flexural_strength: not a finite number"},
        {"wrong type", replace(g, "speed = 0.3", "speed = \"fast\""), ":8:9: manoeuvre.speed: expected a number"},
        {"bad choice", replace(g, "type = \"straight\"", "type = \"zigzog\""),
         ":7:8: manoeuvre.type: 'zigzog' is not a valid choice (allowed: straight, backing, constant_radius, "
         "pure_sway, pure_yaw, star, table, sequence, stationary; free: turning_circle, zigzag, self_propelled, "
         "controls)"},
        {"free manoeuvre without dynamics", replace(g, "type = \"straight\"", "type = \"zigzag\""),
         ":7:8: manoeuvre.type: 'zigzag' is a free manoeuvre and needs [ship] dynamics = FILE (hulls/README.md)"},
        {"missing table", replace(g, "[simulation]\ndt = 0.01\n", ""), ":1:1: simulation: missing required table"},
        {"dt too large", replace(g, "dt = 0.01", "dt = 1.0"), ":10:1: simulation.dt: dt = 1 s moves the hull"},
        {"no steady window", replace(g, "duration = 40.0", "duration = 5.0"),
         ":9:12: manoeuvre.duration: 5 s leaves no steady window"},
        {"syntax", replace(g, "dt = 0.01", "dt = = 0.01"), ":11:6: syntax"},
        {"unknown option", g + "[options]\nsegmnets_per_side = 50\n", ":13:1: options.segmnets_per_side: unknown key"},
        {"speed twice", replace(g, "speed = 0.3", "speed = 0.3\nspeed_kn = 1.0"),
         ":9:12: manoeuvre.speed_kn: speed given twice"},
        {"density above water",
         replace(g, "flexural_strength = 31.5e3", "flexural_strength = 31.5e3\ndensity = 1000.0"),
         ":6:11: ice.density: 1000 is out of range (allowed: [700, 1000))"},
        {"hull missing", replace(g, test::source_path("hulls/terry_fox_model.toml"), "nope.toml"),
         ":2:8: ship.hull: file not found"},
        {"unknown top-level table", g + "[oputput]\nsteady_from = 10\n",
         ":12:2: oputput: unknown key (allowed: channel, description, ice, ice_field, manoeuvre, name, options, "
         "output, ship, simulation)"},
        {"poisson 0.5", replace(g, "thickness = 0.040", "thickness = 0.040\npoisson = 0.5"),
         ":5:11: ice.poisson: 0.5 is out of range (allowed: [0, 0.5))"},
        {"water density", replace(g, "thickness = 0.040", "thickness = 0.040\nwater_density = 900"),
         ":5:17: ice.water_density: 900 is out of range (allowed: [950, 1100])"},
        {"friction", replace(g, "thickness = 0.040", "thickness = 0.040\nfriction = 2.0"),
         ":5:12: ice.friction: 2 is out of range (allowed: [0, 1])"},
        {"elastic modulus zero", replace(g, "thickness = 0.040", "thickness = 0.040\nelastic_modulus = 0"),
         ":5:19: ice.elastic_modulus: 0 is out of range (allowed: (0, 2e+10])"},
        {"crushing negative", replace(g, "thickness = 0.040", "thickness = 0.040\ncrushing_strength = -1e3"),
         ":5:21: ice.crushing_strength: -1000 is out of range"},
        {"thickness too large", replace(g, "thickness = 0.040", "thickness = 7.0"),
         ":4:13: ice.thickness: 7 is out of range (allowed: (0, 5])"},
        {"radius zero", replace(g, "type = \"straight\"", "type = \"constant_radius\"\nradius = 0.0"),
         ":8:10: manoeuvre.radius: 0 is out of range (allowed: (0, 1e+06])"},
        {"radius missing", replace(g, "type = \"straight\"", "type = \"constant_radius\""),
         ":6:1: manoeuvre.radius: missing required key"},
        {"drift too large",
         replace(g, "type = \"straight\"", "type = \"constant_radius\"\nradius = 10.0\ndrift_deg = 95.0"),
         ":9:13: manoeuvre.drift_deg: 95 is out of range (allowed: [-89, 89])"},
        {"turn direction",
         replace(g, "type = \"straight\"", "type = \"constant_radius\"\nradius = 10.0\nturn = \"left\""),
         ":9:8: manoeuvre.turn: 'left' is not a valid choice (allowed: starboard, port)"},
        {"amplitude negative",
         replace(g, "type = \"straight\"", "type = \"pure_sway\"\namplitude = -1.0\nperiod = 200.0"),
         ":8:13: manoeuvre.amplitude: -1 is out of range (allowed: [0, 10000])"},
        {"period zero", replace(g, "type = \"straight\"", "type = \"pure_yaw\"\namplitude = 1.0\nperiod = 0.0"),
         ":9:10: manoeuvre.period: 0 is out of range (allowed: (0, 1e+06])"},
        {"star legs", replace(g, "type = \"straight\"", "type = \"star\"\nleg_duration = 30.0\nlegs = 0"),
         ":9:8: manoeuvre.legs: 0 is out of range (allowed: integer in [1, 1000])"},
        {"star ramp", replace(g, "type = \"straight\"", "type = \"star\"\nleg_duration = 3.0\nramp = 2.0"),
         ":9:8: manoeuvre.ramp: 2 s is more than half a leg (3 s)"},
        {"table file missing", replace(g, "type = \"straight\"\nspeed = 0.3", "type = \"table\"\nfile = \"none.csv\""),
         ":8:8: manoeuvre.file: file not found"},
        {"leg duration",
         replace(g, "type = \"straight\"\nspeed = 0.3\nduration = 40.0\n",
                 "duration = 40.0\ntype = \"sequence\"\n[[manoeuvre.leg]]\ntype = \"straight\"\nspeed = 0.3\nduration "
                 "= -5.0\n"),
         ":12:12: manoeuvre.leg[1].duration: -5 is out of range (allowed: (0, 1e+07])"},
        {"segments", g + "[options]\nsegments_per_side = 2\n",
         ":13:21: options.segments_per_side: 2 is out of range (allowed: integer in [4, 4000])"},
        {"breaking factor", g + "[options]\nbreaking_factor = -1\n",
         ":13:19: options.breaking_factor: -1 is out of range (allowed: [0, 100])"},
        {"update distance", g + "[options]\nchannel_update_distance = 20\n",
         ":13:27: options.channel_update_distance: 20 is out of range (allowed: [0, 10])"},
        {"update floor", g + "[options]\nchannel_update_min_distance = 0.5\n",
         ":13:31: options.channel_update_min_distance: 0.5 is out of range (allowed: [0, 0.1])"},
        {"contact tolerance", g + "[options]\ncontact_tolerance = 0\n",
         ":13:21: options.contact_tolerance: 0 is out of range (allowed: [1e-09, 0.1])"},
        {"bad option choice", g + "[options]\nturning_drag = \"quadratic\"\n",
         ":13:16: options.turning_drag: 'quadratic' is not a valid choice (allowed: moment_consistent, "
         "literal_0_1675)"},
        {"option wrong type", g + "[options]\nbreaking = \"yes\"\n",
         ":13:12: options.breaking: expected true or false"},
        {"edge gap", g + "[channel]\nedge_gap = -1.0\n",
         ":13:12: channel.edge_gap: -1 is out of range (allowed: [0, 10000])"},
        {"open water extent", g + "[channel]\nopen_water_extent = 0.5\n",
         ":13:21: channel.open_water_extent: 0.5 is out of range (allowed: [1, 100])"},
        {"steady after end", g + "[output]\nsteady_from = 50.0\n",
         ":13:15: output.steady_from: 50 s is not before the end of the run"},
        {"timeseries every", g + "[output]\ntimeseries_every = 0\n",
         ":13:20: output.timeseries_every: 0 is out of range (allowed: integer in [1, 1000000])"},
        {"snapshot negative", g + "[output]\nsnapshot_every = -1.0\n",
         ":13:18: output.snapshot_every: -1 is out of range (allowed: [0, 1e+07])"},
        {"dt zero", replace(g, "dt = 0.01", "dt = 0.0"), ":11:6: simulation.dt: 0 is out of range (allowed: (0, 10])"},
        {"duration inf", replace(g, "duration = 40.0", "duration = inf"),
         ":9:12: manoeuvre.duration: not a finite number"},
        {"heading both units", replace(g, "duration = 40.0", "duration = 40.0\nheading_deg = 10\nheading_rad = 0.1"),
         ":10:15: manoeuvre.heading_deg: given twice"},
        // A model check reported at its own key and line (not at simulation.dt), and before the
        // window's duration check.
        {"region bow tie",
         g + "[ice_field]\n[[ice_field.region]]\npolygon_m = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]\n",
         ":14:13: ice_field.region[1].polygon_m: not a simple polygon"},
        {"region bow tie before the duration",
         replace(g, "duration = 40.0", "duration = 5.0") +
             "[ice_field]\n[[ice_field.region]]\npolygon_m = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]\n",
         ":14:13: ice_field.region[1].polygon_m: not a simple polygon"},
        {"window after the end", g + "[output]\n[[output.window]]\nfrom_s = 10.0\nto_s = 50.0\n",
         ":15:8: output.window[1].to_s: to_s = 50 s (allowed: from_s = 10 s < to_s <= manoeuvre.duration = 40 s)"},
        {"window twice",
         g + "[output]\n[[output.window]]\nname = \"a\"\nfrom_s = 1.0\n[[output.window]]\nname = \"a\"\nfrom_s = 2.0\n",
         ":17:8: output.window[2].name: 'a' is given twice"},
    };
    int i = 0;
    for (const auto& c : cases) {
        const std::string p = write_temp("ihi_bad_" + std::to_string(i++) + ".toml", c.content);
        try {
            load_scenario(p);
            ADD_FAILURE() << c.what << ": no error";
        } catch (const error& e) {
            const std::string msg = e.what();
            EXPECT_EQ(e.code(), errc::invalid_input) << c.what;
            EXPECT_EQ(msg.rfind(p + ":", 0), 0u) << c.what << ": " << msg;
            EXPECT_NE(msg.find(c.expect), std::string::npos) << c.what << ": " << msg;
            EXPECT_EQ(msg.find('\n'), std::string::npos) << c.what << ": one line";
        }
    }
}

TEST(ScenarioWarnings, DoubtfulButRunnableInputWarns) {
    const std::string g = with_hull(good_scenario);
    auto kinds = [](const scenario& s) {
        std::string k;
        for (const auto& [kind, text] : s.warnings) k += kind + ";";
        return k;
    };
    // A region 1 km off a 40 s straight run at 0.3 m/s (12 m of track; L = 1.9 m): never met.
    const scenario far =
        load_scenario(write_temp("far.toml", g + "[ice_field]\n[[ice_field.region]]\n"
                                                 "polygon_m = [[1000.0, 0.0], [1010.0, 0.0], [1010.0, 10.0]]\n"));
    ASSERT_EQ(kinds(far), "region_not_reached;");
    EXPECT_NE(far.warnings[0].second.find(":14: ice_field.region[1].polygon_m: the track never comes within"),
              std::string::npos)
        << far.warnings[0].second;
    // A region across the track: no warning.
    const scenario near = load_scenario(
        write_temp("near.toml", g + "[ice_field]\n[[ice_field.region]]\n"
                                    "polygon_m = [[5.0, -5.0], [50.0, -5.0], [50.0, 5.0], [5.0, 5.0]]\n"));
    EXPECT_EQ(kinds(near), "");
    // A one-point existing channel track: a disc, not a channel.
    const scenario one = load_scenario(
        write_temp("one.toml", g + "[ice_field]\nchannel_track_m = [[5.0, 0.0]]\nchannel_width_m = 1.0\n"));
    EXPECT_EQ(kinds(one).rfind("channel_track_one_point;", 0), 0u) << kinds(one);
    // A drift direction outside [0, 360) deg: read modulo 360, with a warning naming the line.
    const std::string table = write_temp("drift.csv", "t_s,speed_mps,direction_deg\n0,0.1,90\n10,0.1,400\n");
    const scenario dir = load_scenario(write_temp("dir.toml", g + "[ice_field]\ndrift_table = \"" + table + "\"\n"));
    ASSERT_EQ(kinds(dir), "drift_direction_range;");
    EXPECT_NE(dir.warnings[0].second.find("drift.csv:3: direction_deg 400 is outside [0, 360) deg; read as 40 deg"),
              std::string::npos)
        << dir.warnings[0].second;
}

TEST(InputErrors, HullCasesNameFileLineAndKey) {
    const std::string hull = R"(name = "box"
[particulars]
length_m = 4.0
beam_m = 1.0
draught_m = 0.4
[mass]
mass_kg = 1000
yaw_inertia_kgm2 = 1000
[waterline]
starboard = [
  [2.0, 0.0, 40],
  [1.0, 0.5, 80],
  [-2.0, 0.5, 80],
  [-2.0, 0.0, 40],
]
)";
    EXPECT_NO_THROW(load_hull(write_temp("ihi_hull_ok.toml", hull)));
    const std::vector<bad_case> cases{
        {"wrong side", replace(hull, "[1.0, 0.5, 80]", "[1.0, 0.5, 80],\n  [-2.5, -0.3, 80]"),
         ":13:10: waterline.starboard[3]: y = -0.3 m is on the wrong side"},
        {"self-crossing", replace(hull, "[-2.0, 0.5, 80],", "[-2.0, 0.5, 80],\n  [1.5, 0.45, 80],"),
         ":9:1: waterline: the closed waterline is not a simple polygon"},
        {"angle out of range", replace(hull, "[1.0, 0.5, 80]", "[1.0, 0.5, 95]"),
         ":12:14: waterline.starboard[2]: angle 95 deg is out of range (allowed: [1, 90] deg)"},
        {"zero-length", replace(hull, "[1.0, 0.5, 80],", "[1.0, 0.5, 80],\n  [1.0, 0.5, 80],"),
         ":13:3: waterline.starboard[3]: coincides with the previous node"},
        {"negative mass", replace(hull, "mass_kg = 1000", "mass_kg = -5"),
         ":7:11: mass.mass_kg: -5 is out of range (allowed: (0, 1e+10])"},
        {"stem off centreline", replace(hull, "[2.0, 0.0, 40]", "[2.0, 0.1, 40]"),
         "waterline.starboard: node 1 (the stem) has y = 0.1 m"},
        {"scale ratio", replace(hull, "name = \"box\"", "name = \"box\"\nscale_ratio = 0.5"),
         ":2:15: scale_ratio: 0.5 is out of range (allowed: [1, 1000])"},
        {"columns", replace(hull, "[waterline]", "[waterline]\ncolumns = [\"x_m\", \"y_m\", \"alpha_deg\"]"),
         ":10:11: waterline.columns: must be"},
        {"row length", replace(hull, "[1.0, 0.5, 80]", "[1.0, 0.5]"),
         ":12:3: waterline.starboard: node 2: expected [x_m, y_m, angle]"},
        {"mass missing", replace(hull, "mass_kg = 1000\n", ""), ":6:1: mass.mass_kg: missing required key"},
        {"nan node", replace(hull, "[1.0, 0.5, 80]", "[nan, 0.5, 80]"),
         ":12:4: waterline.starboard[2]: not a finite number"},
        {"reversed order",
         replace(replace(hull, "[2.0, 0.0, 40]", "[-2.0, 0.0, 40]"), "[-2.0, 0.0, 40],\n]", "[2.0, 0.0, 40],\n]"),
         "the first node must be the stem"},
        {"unknown key", replace(hull, "draught_m = 0.4", "draft_m = 0.4"),
         ":2:1: particulars.draught_m: missing required key (allowed: (0, 50]); found unknown key 'draft_m' at line 5"},
        {"beam mismatch", replace(hull, "beam_m = 1.0", "beam_m = 2.0"),
         "particulars.beam_m: 2 m disagrees with the waterline's beam 1 m"},
        // The [source] table of an imported hull (hulls/README.md, "Importing a hull").
        {"source kind", hull + "[source]\nkind = \"cad\"\nfile = \"x.stl\"\ndraught_m = 1\n",
         ":17:8: source.kind: 'cad' is not a valid choice (allowed: mesh, offsets)"},
        {"source file missing", hull + "[source]\nkind = \"mesh\"\ndraught_m = 1\n",
         ":16:1: source.file: missing required key (allowed: a string)"},
        {"source trim", hull + "[source]\nkind = \"mesh\"\nfile = \"x.stl\"\ndraught_m = 1\ntrim_deg = 60\n",
         ":20:12: source.trim_deg: 60 is out of range (allowed: [-45, 45])"},
        {"source unknown key", hull + "[source]\nkind = \"mesh\"\nfile = \"x.stl\"\ndraught_m = 1\ntrim = 1\n",
         ":20:1: source.trim: unknown key (allowed: band_m,"},
    };
    int i = 0;
    for (const auto& c : cases) {
        const std::string p = write_temp("ihi_badhull_" + std::to_string(i++) + ".toml", c.content);
        try {
            load_hull(p);
            ADD_FAILURE() << c.what << ": no error";
        } catch (const error& e) {
            const std::string msg = e.what();
            EXPECT_EQ(msg.rfind(p + ":", 0), 0u) << c.what << ": " << msg;
            EXPECT_NE(msg.find(c.expect), std::string::npos) << c.what << ": " << msg;
        }
    }
}

TEST(InputErrors, EveryManoeuvreTypeLoadsFromAScenario) {
    const std::string table = write_temp("ihi_table.csv", "t_s,u_mps,v_mps,r_degps\n0,0.3,0,0\n100,0.3,0,1.0\n");
    const std::string base = with_hull(good_scenario);
    const std::string common = replace(base, "type = \"straight\"\nspeed = 0.3\n", "TYPE");
    const std::vector<std::pair<std::string, std::string>> cases{
        {"constant_radius", "type = \"constant_radius\"\nspeed = 0.3\nradius = 10.0\ndrift_deg = 5.0\nturn = \"port\"\n"},
        {"pure_sway", "type = \"pure_sway\"\nspeed = 0.6\namplitude = 2.5\nperiod = 200.0\n"},
        {"pure_yaw", "type = \"pure_yaw\"\nspeed_kn = 1.0\namplitude = 2.5\nperiod = 200.0\n"},
        {"star", "type = \"star\"\nspeed = 0.2\nleg_duration = 30.0\nheading_change_deg = 45.0\nlegs = 2\n"},
        {"velocity_table", "type = \"table\"\nfile = \"" + table + "\"\n"},
        {"sequence", "type = \"sequence\"\n[[manoeuvre.leg]]\ntype = \"straight\"\nspeed = 0.3\nduration = 10.0\n"
                     "[[manoeuvre.leg]]\ntype = \"constant_radius\"\nspeed = 0.3\nradius = 10.0\nduration = 30.0\ntransition = 3.0\n"},
    };
    for (const auto& [expect, text] : cases) {
        std::string content = common;
        // The sequence's leg tables must come last in [manoeuvre]: put the manoeuvre at the end.
        content = replace(content, "[manoeuvre]\nTYPEduration = 40.0\n", "");
        content += "[manoeuvre]\nduration = 40.0\n" + text;
        const std::string p = write_temp("ihi_manoeuvre_" + expect + ".toml", content);
        try {
            const scenario s = load_scenario(p);
            EXPECT_EQ(s.manoeuvre->type(), expect) << p;
        } catch (const error& e) {
            ADD_FAILURE() << expect << ": " << e.what();
        }
    }
    // A leg with an unknown key names the leg.
    std::string bad = replace(common, "[manoeuvre]\nTYPEduration = 40.0\n", "");
    bad += "[manoeuvre]\nduration = 40.0\ntype = \"sequence\"\n[[manoeuvre.leg]]\ntype = \"straight\"\nspeed = 0.3\nduration = 10.0\nradius = 3.0\n";
    const std::string p = write_temp("ihi_manoeuvre_badleg.toml", bad);
    try {
        load_scenario(p);
        ADD_FAILURE() << "no error";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("manoeuvre.leg[1].radius: unknown key"), std::string::npos) << e.what();
    }
}

TEST(InputErrors, OptionsTextNamesTheKeyLikeAScenario) {
    // read_options_text (ihi_model_create, ihi.Model(options=...)): the same reader and the same
    // dotted key as a scenario's [options] table, under the given source name.
    EXPECT_EQ(read_options_text("segments_per_side = 40\nclearing = false\n").segments_per_side, 40);
    try {
        read_options_text("clearing = false\nsegmnets_per_side = 50\n", "opts");
        ADD_FAILURE() << "no error";
    } catch (const error& e) {
        const std::string m = e.what();
        EXPECT_EQ(e.code(), errc::invalid_input);
        EXPECT_EQ(m.rfind("opts:2:1: options.segmnets_per_side: unknown key", 0), 0u) << m;
    }
}

TEST(InputErrors, HullParameterConsistencyErrorsNameFileLineAndKey) {
    // The generator's rules (entrance angle too blunt for the bow, run too steep, midbody too long,
    // transom too wide) used to come without a position: `hull parameters: entrance_angle_deg: ...`.
    std::ifstream in(test::source_path("hulls/terry_fox.params.toml"));
    const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::vector<bad_case> cases{
        {"too blunt", replace(good, "entrance_angle_deg = 30.0", "entrance_angle_deg = 75.0"),
         ":17:22: entrance_angle_deg: too blunt for the bow length"},
        {"too blunt, radians", replace(good, "entrance_angle_deg = 30.0", "entrance_angle_rad = 1.3"),
         ":17:22: entrance_angle_rad: too blunt"},
        {"run too steep", replace(good, "run_angle_deg = 18.0", "run_angle_deg = 40.0"),
         ":20:17: run_angle_deg: too steep for the run length"},
        {"midbody too long", replace(good, "midbody_length_m = 28.0", "midbody_length_m = 60.0"),
         ":15:20: midbody_length_m: bow + midbody = 86 m must be shorter"},
        {"transom too wide", replace(good, "transom_half_beam_m = 5.5", "transom_half_beam_m = 9.0"),
         ":16:23: transom_half_beam_m: 9 m must be in (0, beam/2 = 8.75 m)"},
    };
    for (const auto& c : cases) {
        const std::string p = write_temp("ihi_bad_params.toml", c.content);
        try {
            load_hull_params(p);
            ADD_FAILURE() << c.what << ": no error";
        } catch (const error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(p + ":", 0), 0u) << c.what << ": " << e.what();
            EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << c.what << ": " << e.what();
        }
    }
}

TEST(InputErrors, MissingRelativeFilesSayWhatTheyWereResolvedAgainst) {
    const fs::path dir = test::test_dir();
    const std::string scen = (dir / "s.toml").string();
    std::ofstream(scen) << replace(good_scenario, "HULL", "hulls/nope.toml");
    try {
        load_scenario(scen);
        ADD_FAILURE() << "no error";
    } catch (const error& e) {
        EXPECT_EQ(std::string(e.what()),
                  scen + ":2:8: ship.hull: file not found: " + (dir / "hulls/nope.toml").string() +
                      " (\"hulls/nope.toml\" is relative to the directory of " + scen + ": " + dir.string() + ")");
    }
    // A relative path given on the command line is resolved against the working directory.
    const fs::path cwd = fs::current_path();
    fs::current_path(dir);
    try {
        load_hull("nope.toml");
        ADD_FAILURE() << "no error";
    } catch (const error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "nope.toml: cannot open file (a relative path, resolved against the working directory " +
                      dir.string() + ": " + (dir / "nope.toml").string() + "): no such file");
    }
    fs::current_path(cwd);
}

namespace {
template <class F>
error caught(F&& f) {
    try {
        f();
    } catch (const error& e) {
        return e;
    }
    ADD_FAILURE() << "no error";
    return error(errc::io_error, "");
}
}  // namespace

TEST(InputErrors, ErrorsCarryTheirLocationAsFields) {
    // What the message says is also in error::site(): no caller needs to parse what().
    // A scenario key: file, line, column (of the value), dotted key, the problem alone.
    const std::string bad =
        write_temp("ihi_fields.toml", with_hull(replace(good_scenario, "thickness = 0.040", "thickness = -0.040")));
    const error e = caught([&] { load_scenario(bad); });
    EXPECT_EQ(e.code(), errc::invalid_input);
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.column(), 13);
    EXPECT_EQ(e.key(), "ice.thickness");
    EXPECT_EQ(std::string(e.what()), bad + ":4:13: ice.thickness: " + e.problem());
    EXPECT_EQ(e.problem().rfind("-0.04 is out of range (allowed: (0, 5]", 0), 0u) << e.problem();
    EXPECT_EQ(e.site().step, -1);
    // An override has no line: the scenario's file, the key.
    const error o = caught([&] {
        load_scenario(test::source_path("validation/terry_fox/straight_v030.toml"), {{"ice.thickness", "-1"}});
    });
    EXPECT_EQ(o.file(), test::source_path("validation/terry_fox/straight_v030.toml"));
    EXPECT_EQ(o.line(), 0);
    EXPECT_EQ(o.key(), "ice.thickness");
    // A table handed to the API: key and row; read from a file, the row's line (blank lines
    // skipped: row 2 is on line 4 here).
    const error r = caught([] { make_pose_table({0.0, 1.0, 2.0}, {{0, 0, 0}, {std::nan(""), 0, 0}, {0, 0, 0}}); });
    EXPECT_EQ(r.key(), "manoeuvre.table");
    EXPECT_EQ(r.row(), 2);
    EXPECT_EQ(r.problem(), "pose is not finite");
    EXPECT_EQ(std::string(r.what()), "manoeuvre.table: row 2: pose is not finite");
    const std::string csv = write_temp("ihi_fields.csv", "t_s,x_m,y_m,psi_rad\n0,0,0,0\n\n1,0,0,2e4\n2,0,0,0\n");
    const error c = caught([&] { load_motion_table(csv); });
    EXPECT_EQ(c.file(), csv);
    EXPECT_EQ(c.line(), 4);
    EXPECT_EQ(c.column(), 0);
    EXPECT_EQ(std::string(c.what()), csv + ":4: heading 20000 rad out of range (allowed: |psi| <= 1e4 rad)");
    // An API struct: the field's name.
    ice_def ice;
    ice.poisson = 0.7;
    const error i = caught([&] { validate_ice(ice, "ice", 1.0); });
    EXPECT_EQ(i.key(), "poisson");
    EXPECT_EQ(std::string(i.what()), "ice: poisson: " + i.problem());
}
