#!/usr/bin/env python3
"""How soon the next query reaches the page after an answer, through dpb-study serve: DPB and Greedy
at K = 20,000 (a Driver set of 40,000 trajectories in halves), the §8.2 schedule, a scripted
participant over HTTP on loopback. Times each answer's POST until its reply (which carries the next
step), and the two drawings of every query as the page fetches them; prints median, 95th percentile and
maximum per condition, for answers inside a batch and those that end one, and the participant
page's size. Not a test. usage: study_http_latency.py DPB_STUDY [participants]
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request

exe = sys.argv[1]
participants = int(sys.argv[2]) if len(sys.argv) > 2 else 2
work = tempfile.mkdtemp(prefix="dpb-http-latency-")
study = os.path.join(work, "study.json")
with open(study, "w") as f:
    json.dump({"name": "latency", "trajectories": {"environment": "driver", "count": 40000, "pairs": "halves"},
               "schedule": {"batches": 5, "batch_size": 6}}, f)
db = os.path.join(work, "study.db")
subprocess.run([exe, "new", study, "--db", db], check=True, capture_output=True)
server = subprocess.Popen([exe, "serve", "--db", db, "--port", "0", "--token", "t" * 8], stdout=subprocess.PIPE,
                          text=True)
try:
    base = re.search(r"(http://127\.0\.0\.1:\d+)/", server.stdout.readline()).group(1)

    def call(method, path, body=None, token=None):
        req = urllib.request.Request(base + path, data=json.dumps(body).encode() if body is not None else None,
                                     method=method)
        if token:
            req.add_header("Authorization", "Bearer " + token)
        with urllib.request.urlopen(req) as r:
            raw = r.read()
            return json.loads(raw) if "json" in r.headers.get("Content-Type", "") else raw

    times = {}
    page_bytes = 0
    query_bytes = []
    for k in range(participants):
        url = call("POST", "/api/x/participants", {"label": f"B{k}"}, "t" * 8)["url"]
        token = url[3:]
        page_bytes = len(call("GET", url))
        step = call("GET", f"/api/p/{token}/next")
        condition = None
        while step["kind"] != "finished":
            where = {"part": step["part"], "item": step["item"]}
            if step["kind"] == "condition_start":
                status = call("GET", "/api/x/status", token="t" * 8)
                condition = next(r for r in status["participants"] if r["label"] == f"B{k}")["condition"]
                step = call("POST", f"/api/p/{token}/continue", where)["next"]
            elif step["kind"] == "query":
                ends = step["query"]["number"] % 6 == 0
                t0 = time.perf_counter()
                step = call("POST", f"/api/p/{token}/answer", dict(where, choice="left", response_ms=500.0))["next"]
                ms = (time.perf_counter() - t0) * 1000
                times.setdefault((condition, ends), []).append(ms)
            elif step["kind"] == "question":
                step = call("POST", f"/api/p/{token}/response", dict(where, value=4))["next"]
                if step["kind"] == "query":  # the next query's two drawings, as the page fetches them
                    t0 = time.perf_counter()
                    left = call("GET", f"/api/p/{token}/trajectory/{step['query']['left']}")
                    right = call("GET", f"/api/p/{token}/trajectory/{step['query']['right']}")
                    times.setdefault(("drawings", False), []).append((time.perf_counter() - t0) * 1000)
                    query_bytes.append(len(json.dumps(step)) + len(json.dumps(left)) + len(json.dumps(right)))
            else:
                step = call("POST", f"/api/p/{token}/continue", where)["next"]
    print(f"participant page: {page_bytes} bytes; one query (its step and two drawings): "
          f"{sorted(query_bytes)[len(query_bytes) // 2]} bytes (median)")
    for (condition, ends), v in sorted(times.items(), key=lambda kv: (kv[0][0], kv[0][1])):
        v.sort()
        what = "two drawings of a query" if condition == "drawings" else \
            f"{condition} answer {'ending' if ends else 'inside'} a batch"
        print(f"  {what:34s} n = {len(v):3d}  median {v[len(v) // 2]:6.1f} ms  p95 {v[len(v) * 95 // 100]:6.1f} ms"
              f"  max {v[-1]:6.1f} ms")
finally:
    os.kill(server.pid, signal.SIGTERM)
    server.wait()
