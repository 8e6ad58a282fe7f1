#!/usr/bin/env python3
"""Writes the request corpus of check_corpus.sh (JSON lines) to standard output.

For each scenario type, every leaf of its resolved document (read from the reference
build's answer, passed as a file argument per type) is probed with values of every
JSON type and numbers at and around every bound the API uses; each object gets an
unknown key; a handful of hand-written requests cover the structured fields
(polygons, lines, schedules), the alternatives and the type/preset rules.
"""
import json
import sys

PROBES = [-1e300, -361, -360, -20.5, -20, -1, -0.5, -0.4, 0, 1e-7, 1e-6, 0.05, 0.1, 0.5,
          1, 1.5, 2, 3, 7, 8, 20, 20.5, 64, 65, 89.9, 90, 90.1, 99, 100, 101, 128, 129,
          360, 361, 499, 500, 1000, 1001, 1025, 1026, 2000, 2001, 1e6, 1000001, 100000,
          100001, 1e7, 10000001, 1e300, 18446744073709551615, -5, "x", None, True, False,
          [], {}, [1, 2], [1, "a"]]


def leaves(doc, path=()):
    if isinstance(doc, dict):
        yield path, doc, True
        for k, v in doc.items():
            yield from leaves(v, path + (k,))
    else:
        yield path, doc, False


def nest(path, value):
    out = value
    for k in reversed(path):
        out = {k: out}
    return out


def emit(req):
    print(json.dumps(req, separators=(",", ":")))


def main():
    for resolved_file in sys.argv[1:]:
        resolved = json.load(open(resolved_file))
        t = resolved["type"]
        emit({"type": t})
        for path, value, is_obj in leaves(resolved):
            if not path or path[0] in ("type", "preset"):
                continue
            if is_obj:
                emit({"type": t, **nest(path, {"no_such_field": 1})})
                emit({"type": t, **nest(path, 5)})
                continue
            for p in PROBES:
                emit({"type": t, **nest(path, p)})
            if isinstance(value, list) and value and not isinstance(value[0], list):
                for i in range(len(value)):
                    for p in (-1e300, -1001, -20.5, -1, 0, 1, 20.5, 1001, 1e8, "x", None):
                        v = list(value)
                        v[i] = p
                        emit({"type": t, **nest(path, v)})
        emit({"type": t, "no_such_field": 1})
    for line in HAND.strip().splitlines():
        print(line.strip())


HAND = r"""
{}
[]
{"type": 5}
{"type": "floating"}
{"preset": "kulluk"}
{"type": "moored", "preset": "hsva"}
{"type": "moored", "preset": "nope"}
{"type": "moored", "preset": 3}
{"type": "towed", "preset": "hsva", "seed": 7}
{"type": "impact", "preset": "timco", "impact": {"count": 10}}
{"type": "towed", "floater": {}, "mooring": {}, "layout": {}, "impact": {}}
{"type": "impact", "tow": {}, "water": {}, "output": {}, "duration_s": 10}
{"type": "moored", "tow": {"line_length_m": 5}}
{"type": "moored", "floater": {"polygon_m": [[-30, -30], [30, -30], [30, 30], [-30, 30]]}}
{"type": "moored", "floater": {"polygon_m": [[-30, -30], [30, -30], [30, 30], [-30, 30]], "diameter_m": 50}}
{"type": "moored", "floater": {"polygon_m": [[-30, -30], [-30, 30], [30, 30], [30, -30]]}}
{"type": "moored", "floater": {"polygon_m": [[0, 0], [1, 0]]}}
{"type": "moored", "floater": {"polygon_m": "square"}}
{"type": "moored", "floater": {"polygon_m": [[0, 0], [1e8, 0], [0, 1]]}}
{"type": "moored", "floater": {"polygon_m": null}}
{"type": "moored", "floater": {"drag": {"enabled": true, "form_drag": 0.5, "draft_m": 10, "width_m": 70}}}
{"type": "moored", "floater": {"drag": {"enabled": "yes", "form_drag": -1, "draft_m": -1, "width_m": "w", "x": 1}}}
{"type": "moored", "mooring": {"lines": [{"fairlead_m": [35, 0], "anchor_m": [600, 0], "curve": [[0, 0], [10, 1e6]]}, {"fairlead_m": [-35, 0], "anchor_m": [-600, 0], "curve": [[0, 0], [10, 1e6]], "mbl_n": 5e6}]}}
{"type": "moored", "mooring": {"lines": [{"fairlead_m": [35, 0], "anchor_m": [600, 0], "curve": [[0, 0], [10, 1e6]]}], "catenary": {"count": 4}}}
{"type": "moored", "mooring": {"lines": []}}
{"type": "moored", "mooring": {"lines": 3}}
{"type": "moored", "mooring": {"lines": [{}]}}
{"type": "moored", "mooring": {"lines": [5]}}
{"type": "moored", "mooring": {"lines": [{"fairlead_m": [35], "anchor_m": "a", "curve": [[0, 0]], "mbl_n": 0, "x": 2}]}}
{"type": "moored", "mooring": {"lines": [{"fairlead_m": [35, 0], "anchor_m": [600, 0], "curve": [[0, 5], [0, 4], [-1, 3]], "mbl_n": null}]}}
{"type": "moored", "mooring": {"lines": [{"fairlead_m": [35, 0], "anchor_m": [600, 0], "curve": [[0, 0], [1, 1], [2, 2], [3, 3]]}, {"fairlead_m": [1e300, 0], "anchor_m": [0, "z"], "curve": [[0, 0], [1, 1], ["q", 2]]}]}}
{"type": "moored", "mooring": {"catenary": {"length_m": 30, "water_depth_m": 32}}}
{"type": "moored", "mooring": {"catenary": {"length_m": 32, "water_depth_m": 32, "count": 2}}}
{"type": "moored", "mooring": {"catenary": null}}
{"type": "moored", "mooring": {"kx_n_m": null, "ky_n_m": null, "krot_nm_rad": null}}
{"type": "moored", "mooring": {"catenary": {"mbl_n": 3e6}}}
{"type": "moored", "mooring": {"mode": "driven"}, "floater": {"drive_velocity_m_s": [1, 0]}}
{"type": "moored", "mooring": {"mode": "fixed", "out_of_range": "extrapolate"}}
{"type": "moored", "ice": {"floes_m": [[[-200, -20], [-180, -20], [-180, 0], [-200, 0]], [[-300, -20], [-280, -20], [-280, 0], [-300, 0]]]}}
{"type": "moored", "ice": {"floes_m": [[[-200, -20], [-180, -20], [-180, 0], [-200, 0]], [[-195, -15], [-175, -15], [-175, 5], [-195, 5]]]}}
{"type": "moored", "ice": {"floes_m": [[[-200, -20], [-200, 0], [-180, 0], [-180, -20]], [[0, 0], [1, 0]], 5, [[0, 0], [1e9, 0], [0, 1]]]}}
{"type": "moored", "ice": {"floes_m": [[[5000, -20], [5020, -20], [5020, 0], [5000, 0]]]}}
{"type": "moored", "ice": {"floes_m": "many"}}
{"type": "moored", "ice": {"floes_m": []}}
{"type": "towed", "ice": {"floes_m": [[[100, -20], [120, -20], [120, 0], [100, 0]]]}}
{"type": "towed", "ice": {"floes_m": [[[-100, -20], [-80, -20], [-80, 0], [-100, 0]]]}}
{"type": "impact", "ice": {"floes_m": [[[0, 0], [1, 0], [1, 1]]]}}
{"type": "towed", "tow": {"speed_schedule": [[0, 0], [10, 1], [10, 2], [5, 3]]}}
{"type": "towed", "tow": {"speed_schedule": [[0, 0.5]]}}
{"type": "towed", "tow": {"speed_schedule": []}}
{"type": "towed", "tow": {"speed_schedule": [[0, 2e7]]}}
{"type": "towed", "tow": {"basin_width_m": 70}}
{"type": "towed", "tow": {"basin_width_m": 76}}
{"type": "towed", "output": {"line_tensions": true}}
{"type": "towed", "output": {"line_tensions": false}}
{"type": "towed", "output": {"line_tensions": "no"}}
{"type": "moored", "output": {"line_tensions": true}}
{"type": "impact", "impact": {"min_energy_gj": 2, "max_energy_gj": 1, "min_size_m": 5, "max_size_m": 1, "min_thickness_m": 2, "max_thickness_m": 1, "min_speed_m_s": 3, "max_speed_m_s": 2}}
{"type": "impact", "impact": {"orientation": "random"}}
{"type": "impact", "impact": {"orientation": "mixed"}}
{"type": "impact", "impact": {"orientation": "sideways"}}
{"type": "moored", "contact": {"wall_length_scale": "centroid", "structure_length_scale": "half_space", "damping": "normal_velocity"}}
{"type": "moored", "contact": {"wall_length_scale": "c", "structure_length_scale": 1, "damping": "x"}}
{"type": "moored", "water": {"sheltering": "none", "drag": false}}
{"type": "moored", "water": {"sheltering": "some"}}
{"type": "moored", "numerics": {"time_step_s": 0.001, "force_time_step": true}}
{"type": "moored", "numerics": {"time_step_s": -1}}
{"type": "moored", "numerics": {"time_step_s": "auto"}}
{"type": "moored", "seed": -1}
{"type": "moored", "seed": 1.5}
{"type": "moored", "seed": 18446744073709551615}
{"type": "moored", "ice": {"tessellations": 2.0}}
{"type": "moored", "ice": {"tessellations": 2.5}}
{"type": "moored", "a~b/c": 1, "\u00e9": 2}
{"type": "moored", "ice": 1, "water": [], "contact": "c", "numerics": null, "floater": 2, "mooring": 3, "layout": 4, "output": 5}
{"type": "moored", "ice": {"concentration": 2, "thickness_m": -1, "mean_floe_size_m": 0, "field_length_m": "a", "field_width_m": null, "density_kg_m3": 99, "tessellations": 0}, "water": {"current_m_s": [30, -30], "density_kg_m3": 100, "form_drag": -1, "skin_drag": -1, "rotational_drag": -1, "added_mass": 11}, "contact": {"elastic_modulus_pa": 0, "stiffness_ratio": 0, "restitution": 0, "friction_ice_ice": -1, "friction_ice_structure": -1, "friction_ice_wall": -1, "pressure_cp_pa": 0, "pressure_dp": 0.5, "pressure_cap": 1}}
{"type": "moored", "ice": {"floes_m": [[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]],[[0,0],[1,0],[1,1],[0,1]]]}, "x1":1,"x2":1,"x3":1,"x4":1,"x5":1,"x6":1,"x7":1,"x8":1,"x9":1,"x10":1,"x11":1,"x12":1,"x13":1,"x14":1,"x15":1,"x16":1,"x17":1,"x18":1,"x19":1,"x20":1,"x21":1,"x22":1,"x23":1,"x24":1,"x25":1,"x26":1,"x27":1,"x28":1,"x29":1,"x30":1,"x31":1,"x32":1,"x33":1,"x34":1,"x35":1,"x36":1,"x37":1,"x38":1,"x39":1,"x40":1,"x41":1,"x42":1,"x43":1,"x44":1,"x45":1,"x46":1,"x47":1,"x48":1,"x49":1,"x50":1,"x51":1,"x52":1,"x53":1,"x54":1,"x55":1,"x56":1,"x57":1,"x58":1,"x59":1,"x60":1,"x61":1,"x62":1,"x63":1,"x64":1,"x65":1,"x66":1,"x67":1,"x68":1,"x69":1,"x70":1,"x71":1,"x72":1,"x73":1,"x74":1,"x75":1,"x76":1,"x77":1,"x78":1,"x79":1,"x80":1,"x81":1,"x82":1,"x83":1,"x84":1,"x85":1,"x86":1,"x87":1,"x88":1,"x89":1,"x90":1,"x91":1,"x92":1,"x93":1,"x94":1,"x95":1,"x96":1,"x97":1,"x98":1,"x99":1,"x100":1,"x101":1}
{"type": "moored", "duration_s": 1e400}
{"type": "moored", "seed": 123456789012345678901234567890}
{"type": "moored", "ice": {"concentration": 0.3
"""

if __name__ == "__main__":
    main()
