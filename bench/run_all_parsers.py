"""The output parsers of bench/run-all: each bench_* program's JSON (or text table) to rows of
(case, peer, ratio, goal, note). Every ratio is peer time / Isolab time (> 1: Isolab faster)."""

import json
import re

# ---------------------------------------------------------------------------------------------
# Output parsing


def json_objects(text):
    """Every top-level JSON object in @p text (a bench may print progress, several objects, or
    a table around them)."""
    decoder = json.JSONDecoder()
    found, at = [], 0
    while True:
        start = text.find("{", at)
        if start < 0:
            return found
        try:
            value, end = decoder.raw_decode(text, start)
        except ValueError:
            at = start + 1
            continue
        if isinstance(value, dict):
            found.append(value)
        at = end


def merged(objects):
    """The bench's objects as one dict (later keys win); raises when there is none."""
    if not objects:
        raise ValueError("no JSON object in its output")
    out = {}
    for o in objects:
        out.update(o)
    return out


def ratio(peer_cost, our_cost):
    """peer / ours, or None where either is missing or not positive."""
    if peer_cost is None or our_cost is None or peer_cost <= 0 or our_cost <= 0:
        return None
    return peer_cost / our_cost


def row(case, peer, value, goal=None, note=""):
    return {"case": case, "peer": peer, "ratio": value, "goal": goal, "note": note}


def parse_reslice(out, _text):
    rows = []
    slices = out.get("slices", "?")
    for key, case in (("axial_ms", "axial slice 512x512"), ("oblique_ms", "oblique slice 512x512")):
        m = out[key]
        rows.append(row(case, "vtkImageReslice", ratio(m["vtkImageReslice"], m["isolab"]), 1.0,
                        "faster_than_vtk target"))
    # The bench's absolute targets, as target / measured.
    rows.append(row("axial slice, ms", "target 4 ms", ratio(4.0, out["axial_ms"]["isolab"]), 1.0))
    rows.append(row("oblique slice, ms", "target 8 ms", ratio(8.0, out["oblique_ms"]["isolab"]), 1.0))
    for r in rows:
        r["note"] = (r["note"] + f"; {slices} slices").lstrip("; ")
    return rows


def parse_iso(out, _text):
    goals = {"ct_torso": 4.0, "ct_torso_noisy": 2.5}  # issue 17: >= 4 vs Flying Edges clean, >= 2.5 noisy
    rows = []
    for volume, v in out["volumes"].items():
        t = {(m["name"], m["threads"]): m for m in v["methods"]}
        dims = "x".join(str(d) for d in v.get("dims", []))

        def sec(name, threads):
            m = t.get((name, threads))
            return m["median_seconds"] if m else None

        def mem(name, threads):
            m = t.get((name, threads))
            return m.get("peak_extra_mb") if m else None

        goal = goals.get(volume)
        for threads in (1, 2):
            rows.append(row(f"{volume} {dims}, {threads} thread{'s' if threads > 1 else ''}", "vtkFlyingEdges3D",
                            ratio(sec("vtk-fe", threads), sec("isolab-mc33", threads)), goal))
        if ("vtk-mc", 1) in t:
            rows.append(row(f"{volume} {dims}, 1 thread", "vtkMarchingCubes", ratio(sec("vtk-mc", 1), sec("isolab-mc33", 1))))
        rows.append(row(f"{volume} {dims}, peak extra memory, 2 threads", "vtkFlyingEdges3D",
                        ratio(mem("vtk-fe", 2), mem("isolab-mc33", 2)), note="memory, not time"))
    return rows


def parse_load(out, _text):
    s = out["median_seconds"]
    slices = out.get("dims", [0, 0, "?"])[2]
    case = f"DICOM series 512x512x{slices}"
    return [row(f"{case}, 1 thread", "ITK ImageSeriesReader", ratio(s["itk"], s["isolab_threads_1"])),
            row(f"{case}, {out.get('threads_all', 'all')} threads", "ITK ImageSeriesReader", ratio(s["itk"], s["isolab_threads_all"]))]


def parse_segment(out, _text):
    g, s = out["region_growing"], out["segment_surfaces"]
    dims = "x".join(str(d) for d in out.get("dims", []))
    return [row(f"region growing {dims}", "itk ConnectedThreshold alone", ratio(g["itk_alone_ms"], g["isolab_ms"])),
            row(f"label surfaces {dims}, unsmoothed", "vtkDiscreteFlyingEdges3D 2 threads",
                ratio(s["vtk_discrete_flying_edges_2t_ms"], s["isolab_unsmoothed_ms"])),
            row(f"label surfaces {dims}, smoothed", "vtkDiscreteFlyingEdges3D 2 threads",
                ratio(s["vtk_discrete_flying_edges_2t_ms"], s["isolab_smoothed_ms"]))]


def parse_mesh(out, _text):
    v = out["vertices_per_triangle_fifo20"]
    target = v.get("target_cache_ordered", 0.75)
    return [row("cache-ordered vertices/triangle (FIFO 20)", f"target {target}", ratio(target, v["cache_ordered"]), 1.0,
                "vertex transforms, not time"),
            row("cache-ordered vertices/triangle (FIFO 20)", "unindexed triangles (3)", ratio(v["unindexed"], v["cache_ordered"]),
                note="vertex transforms, not time")]


def parse_dvr(out, _text):
    px = "x".join(str(p) for p in out.get("pixels", []))
    note = f"{out.get('isolab_mapper', '?')} on {str(out.get('renderer', '?')).strip()}"
    # Frames per second: isolab fps / vtk fps is vtk time / isolab time.
    return [row(f"CT bone {px}, still frames", "vtkSmartVolumeMapper, plain window", ratio(out["isolab_fps"], out["vtk_fps"]), note=note)]


def parse_raytrace(out, _text):
    rows = []
    scenes = out.get("scenes", [])
    for s in scenes:
        name = s.get("scene") or s.get("name") or "?"
        if "error" in s:
            rows.append(row(name, "POV-Ray 3.7", None, note=s["error"]))
            continue
        render = s.get("isolab_render_seconds")
        if s.get("povray_trace_seconds"):
            # Issue 17: >= 2 against POV-Ray's own trace time (its start-up and parse left out).
            rows.append(row(f"{name}, trace time", "POV-Ray 3.7 trace", ratio(s["povray_trace_seconds"], render), 2.0))
        rows.append(row(f"{name}, wall time", "POV-Ray 3.7 process", ratio(s.get("povray_seconds"), s.get("isolab_seconds"))))
    if not scenes:
        raise ValueError("no scenes in its output")
    return rows


def parse_embree(out, _text):
    m = out["mrays_per_s_median"]
    rows = []
    for kind in ("primary", "shadow", "all"):
        # Mrays/s: isolab / embree is embree time / isolab time. Issue 17: >= 1/1.2.
        rows.append(row(f"{out.get('triangles', '?')} triangles, {kind} rays", "Embree 3",
                        ratio(m["isolab"][kind], m["embree"][kind]), 1 / 1.2))
    return rows


def parse_nurbs(out, _text):
    rows = []
    for shape in ("sphere", "torus"):
        if shape not in out:
            continue
        s = out[shape]
        # rays/s: nurbs / primitive is primitive time / nurbs time.
        rows.append(row(f"{shape}, exact NURBS", "analytic primitive (ours)", s["nurbs"]["ratio_to_primitive"]))
        if "mesh" in s:
            rows.append(row(f"{shape}, exact NURBS", f"tessellation, {s['mesh']['triangles']} triangles (ours)", s.get("nurbs_over_mesh")))
    return rows


def parse_splines(out, _text):
    rows = []
    for r in out["rows"]:
        if r.get("occt_ms") is None:
            continue
        rows.append(row(r["work"], "Open CASCADE 7.6, 1 thread", ratio(r["occt_ms"], r["ours_ms"])))
    return rows


def parse_subdivision(out, _text):
    rows = []
    for c in out["cases"]:
        name = c["case"]
        if "far_ms" in c:
            rows.append(row(name, "OpenSubdiv 3.5 Far", ratio(c["far_ms"], c["ours_ms"])))
            rows.append(row(name, "OpenMesh", ratio(c["openmesh_ms"], c["ours_ms"])))
        elif "uniform_ms" in c:
            rows.append(row(name, "our uniform refinement", ratio(c["uniform_ms"], c["adaptive_ms"])))
    return rows


def parse_iso_sparse(out, _text):
    # One grid per case; the goal (issue 17) holds on the sparse inputs: the thresholded CT and the
    # level set. Isolab without normals is the like-for-like figure (volumeToMesh computes none).
    rows = []
    for key, goal in (("ct-band", 1.0), ("blend", 1.0), ("ct", None)):
        if key not in out:
            continue
        c = out[key]
        ours, normals, peer = c["isolab_sparse"], c["isolab_sparse_normals"], c["openvdb_volumeToMesh"]
        grid = c.get("grid", {})
        note = (f"grid {grid.get('memory', '?')}, peak {ours.get('peak_memory', '?')} vs {peer.get('peak_memory', '?')}, "
                f"{ours.get('triangles', '?')} triangles")
        rows.append(row(f"{key}: {c.get('volume', key)}", "OpenVDB volumeToMesh", ratio(peer["seconds"], ours["seconds"]), goal, note))
        rows.append(row(f"{key}, Isolab with normals", "OpenVDB volumeToMesh", ratio(peer["seconds"], normals["seconds"])))
    return rows


SIZE_UNITS = {"": 1, "B": 1, "K": 1 << 10, "KB": 1 << 10, "KIB": 1 << 10, "M": 1 << 20, "MB": 1 << 20, "MIB": 1 << 20,
              "G": 1 << 30, "GB": 1 << 30, "GIB": 1 << 30, "T": 1 << 40, "TB": 1 << 40, "TIB": 1 << 40}


def parse_bytes(text):
    m = re.fullmatch(r"\s*([\d.]+)\s*([A-Za-z]*)\s*", str(text))
    if not m or m.group(2).upper() not in SIZE_UNITS:
        return None
    return float(m.group(1)) * SIZE_UNITS[m.group(2).upper()]


def parse_iso_large(out, _text):
    budget = parse_bytes(out.get("budget", ""))
    size = f"{out.get('file_bytes', 0) / (1 << 30):.0f} GiB volume"
    note = f"{out.get('stream_seconds', '?')} s streamed, peak RSS {out.get('peak_rss', '?')}"
    return [row(f"{size}, peak resident memory", f"budget {out.get('budget', '?')}", ratio(budget, out.get("peak_rss_bytes")), 1.0,
                note)]


def parse_iso_mpi(out, _text):
    """1 rank against 2 (pvbatch over MPI, tests/paraview/iso_mpi.py) and against isolab-cli iso."""
    dims = "x".join(str(d) for d in out.get("dims", []))
    ranks = out.get("ranks", {})
    one, two = ranks.get("1", {}), ranks.get("2", {})
    mib = lambda r, k: f"{r.get(k, 0) / (1 << 20):.0f} MiB"
    rows = [row(f"{dims} MC33 under pvbatch, 2 ranks, wall time", "1 rank", ratio(one.get("wall_seconds"), two.get("wall_seconds")), None,
                f"{one.get('wall_seconds', 0):.2f} s / {two.get('wall_seconds', 0):.2f} s, pvbatch start-up included"),
            row(f"{dims} reader to merge, 2 ranks", "1 rank", ratio(one.get("pipeline_seconds"), two.get("pipeline_seconds"))),
            row(f"{dims} peak memory per rank over pvbatch's own, 2 ranks", "1 rank",
                ratio(one.get("data_rss_bytes_per_rank"), two.get("data_rss_bytes_per_rank")), None,
                f"{mib(one, 'data_rss_bytes_per_rank')} / {mib(two, 'data_rss_bytes_per_rank')}; "
                f"whole peaks {mib(one, 'peak_rss_bytes_per_rank')} / {mib(two, 'peak_rss_bytes_per_rank')}"),
            row(f"{dims} pvbatch 1 rank, wall time", "isolab-cli iso, one process", ratio(out.get("cli_wall_seconds"), one.get("wall_seconds")))]
    return rows


def parse_radiosity(_out, text):
    """The text table: per size, progressive against hierarchical (both ours); capped runs noted."""
    rows = []
    for line in text.splitlines():
        m = re.match(r"^(\S+)\s+(\d+)\s+\|(.*)$", line)
        if not m:
            continue
        cells = [c.strip() for c in m.group(3).split("|")]
        if len(cells) < 3:
            continue
        seconds = [re.match(r"([\d.]+) s", c) for c in cells]
        progressive = seconds[0]
        if not progressive:
            continue
        note = "progressive capped: a lower bound" if "(capped)" in cells[0] else ""
        for at, method in ((1, "substructured progressive"), (2, "hierarchical")):
            if not seconds[at]:
                continue
            n = note
            if "capped" in cells[at] or "not converged" in cells[at]:
                n = (n + f"; {method} did not converge").lstrip("; ")
            rows.append(row(f"Cornell box {m.group(1)} ({m.group(2)} elements), {method}", "our progressive refinement",
                            ratio(float(progressive.group(1)), float(seconds[at].group(1))), note=n))
    if not rows:
        raise ValueError("no size rows in its table")
    return rows


def parse_animation(_out, text):
    """The text tables: cloth 'Isolab PBD / Bullet = R' (steps/s), skinning's 'Eigen LBS / ours' column
    and the pressure solve's 'Eigen/ours solve' column (both times: peer / ours)."""
    rows, section, grid = [], None, ""
    for line in text.splitlines():
        m = re.search(r"Isolab PBD / Bullet = ([\d.]+)", line)
        if m:
            threads = line.split()[2]
            rows.append(row(f"cloth 100x100 PBD, {threads} thread{'s' if threads != '1' else ''}", "Bullet soft body", float(m.group(1))))
            continue
        if "Eigen LBS / ours" in line:
            section = "skinning"
            continue
        g = re.match(r"^pressure solve: the Poisson matrix of an? (.+?) random field", line)
        if g:
            grid = g.group(1)
            continue
        if "Eigen/ours solve" in line:
            section = "pressure"
            continue
        if not line.strip() or line.startswith("("):
            section = None
            continue
        if section == "skinning":
            m = re.match(r"^(.+?)\s+(\d+)\s+[\d.]+ \|\s+([\d.]+) \|", line)
            if m and not m.group(1).startswith("Eigen"):
                threads = m.group(2)
                rows.append(row(f"skinning {m.group(1).strip()}, {threads} thread{'s' if threads != '1' else ''}", "Eigen LBS, 1 thread",
                                float(m.group(3))))
        elif section == "pressure":
            m = re.match(r"^(.+?)\s+[\d.]+\s+[\d.]+\s+\d+\s+\S+\s+([\d.]+)\s*$", line)
            if m and not m.group(1).startswith("Eigen"):
                rows.append(row(f"pressure solve {grid}: {m.group(1).strip()}", "Eigen CG + IncompleteCholesky, 1 thread", float(m.group(2))))
    if not rows:
        raise ValueError("no ratio in its tables")
    return rows


def parse_generic(out, _text):
    """A bench this script does not know: its X_over_isolab / X_over_ours ratios (and the inverse of
    isolab_over_X / ours_over_X), at any depth."""
    rows = []

    def walk(value, path):
        if isinstance(value, dict):
            for k, v in value.items():
                walk(v, path + [k])
        elif isinstance(value, (int, float)) and not isinstance(value, bool) and path:
            key = path[-1]
            m = re.match(r"^(?:ratio_|time_)?(\w+?)_over_(\w+)$", key)
            if not m:
                return
            a, b = m.groups()
            case = "/".join(path[:-1]) or key
            if b in ("isolab", "ours") or b.startswith("isolab"):
                rows.append(row(case, a, float(value)))
            elif a in ("isolab", "ours") and value > 0:
                rows.append(row(case, b, 1 / float(value)))

    walk(out, [])
    return rows
