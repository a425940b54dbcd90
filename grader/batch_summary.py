"""What a class's grading writes about the finished students (grader/batch.py): summary.csv's
rows, index.html (with the class overview, grader/overview.py) and overview.csv, and the
progress line on stderr while it grades."""
import csv
import html
import io
import os
import sys
import time

import overview
from batch_files import read_json, write_atomic

CSV_COLUMNS = ["student", "kind", "test", "lab", "score", "max_score", "status", "visibility"]


def finished(student_dir):
    """done.json of a finished student folder, or None."""
    done = read_json(os.path.join(student_dir, "done.json"))
    if not isinstance(done, dict) or "sha256" not in done:
        return None
    if read_json(os.path.join(student_dir, "results.json")) is None:
        return None
    return done


def fmt_score(x):
    """A score as the CSV writes it: an integer without a decimal point, otherwise at most 4
    decimals with no trailing zeros (so equal results always give equal bytes)."""
    x = round(float(x), 4)
    if x == int(x):
        return str(int(x))
    return f"{x:.4f}".rstrip("0").rstrip(".")


def student_rows(sid, student_dir, done):
    """(summary.csv's rows, the tests as the overview reads them) of a finished student."""
    results = read_json(os.path.join(student_dir, "results.json")) or {}
    rows, total, total_max = [], 0.0, 0.0
    for t in results.get("tests", []):
        score, max_score = float(t.get("score", 0) or 0), float(t.get("max_score", 0) or 0)
        total += score
        total_max += max_score
        tags = t.get("tags") or [""]
        rows.append([overview.csv_text(sid), "test", t.get("name", ""), tags[0], fmt_score(score),
                     fmt_score(max_score), t.get("status", ""), t.get("visibility", "")])
    rows.append([overview.csv_text(sid), "total", "", "", fmt_score(total), fmt_score(total_max),
                 done.get("status", ""), ""])
    return rows, overview.student_tests(results)


def collect(out, ids):
    """student id -> (done, summary rows, tests) for the finished folders of these ids."""
    got = {}
    for sid in ids:
        d = os.path.join(out, "students", sid)
        done = finished(d)
        if done is not None:
            got[sid] = (done, *student_rows(sid, d, done))
    return got


def summary_csv(students):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for sid in sorted(students):
        w.writerows(students[sid][1])
    return buf.getvalue()


def index_html(students, title):
    """The class's page: the overview first (grader/overview.py: scores, failure rates and
    diagnoses, drawn), then every student's total, linking their report."""
    e = html.escape
    ok = sum(1 for d, _, _ in students.values() if d.get("status") == "graded")
    view = overview.Overview({sid: (d, tests) for sid, (d, _, tests) in students.items()})
    lines = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             f"<title>{e(title)}</title>",
             "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left}td.n{text-align:right}"
             "tr.bad td{background:#fdd}" + overview.STYLE + "</style></head><body>",
             f"<h1>{e(title)}</h1>",
             f"<p>{len(students)} students: {ok} graded, {len(students) - ok} whose grading failed or was "
             "incomplete. The per-test rows are in <a href=\"summary.csv\">summary.csv</a>; the students' table "
             "is <a href=\"#students\">below the overview</a>.</p>",
             view.html(),
             '<h2 id="students">Students</h2>',
             "<table><tr><th>student</th><th>score</th><th>max</th><th>status</th><th>tests failed</th></tr>"]
    for sid in sorted(students):
        done, rows, _ = students[sid]
        total = rows[-1]
        failed = sum(1 for r in rows[:-1] if r[6] != "passed")
        cls = "" if done.get("status") == "graded" else ' class="bad"'
        lines.append(f'<tr{cls}><td><a href="{e(overview.report_link(sid))}">{e(sid)}</a></td>'
                     f'<td class="n">{total[4]}</td><td class="n">{total[5]}</td><td>{e(total[6])}</td>'
                     f'<td class="n">{failed}</td></tr>')
    lines.append("</table>")
    lines.append("</body></html>")
    return "\n".join(lines) + "\n", view.csv()


def write_summary(out, students, title):
    work = os.path.join(out, ".work")
    page, figures = index_html(students, title)
    write_atomic(os.path.join(out, "summary.csv"), summary_csv(students), work)
    write_atomic(os.path.join(out, "overview.csv"), figures, work)
    write_atomic(os.path.join(out, "index.html"), page, work)


# --- progress --------------------------------------------------------------------------------

class Progress:
    """done / failed / left and an ETA on stderr: one line redrawn in place on a terminal,
    one line per finished student otherwise (logs, CI)."""

    def __init__(self, total, kept):
        self.total, self.done, self.failed = total, kept, 0
        self.start, self.graded = time.monotonic(), 0
        self.tty = sys.stderr.isatty()

    def eta(self):
        left = self.total - self.done - self.failed
        if left == 0:
            return "0:00"
        if self.graded == 0:
            return "--:--"
        s = int((time.monotonic() - self.start) / self.graded * left + 0.5)
        return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"

    def counts(self):
        left = self.total - self.done - self.failed
        return f"done {self.done}, failed {self.failed}, left {left}, ETA {self.eta()}"

    def bar(self):
        width, n = 30, self.done + self.failed
        fill = width * n // self.total if self.total else width
        return f"[{'#' * fill}{'.' * (width - fill)}] {n}/{self.total} {self.counts()}"

    def draw(self):
        if self.tty:
            sys.stderr.write("\r\033[K" + self.bar())
            sys.stderr.flush()

    def student(self, sid, ok, line):
        self.graded += 1
        if ok:
            self.done += 1
        else:
            self.failed += 1
        n = self.done + self.failed
        if self.tty:
            if not ok:
                sys.stderr.write(f"\r\033[K{sid}: {line}\n")
            self.draw()
        else:
            width = len(str(self.total))
            sys.stderr.write(f"[{n:{width}d}/{self.total}] {sid}: {line} ({self.counts()})\n")
            sys.stderr.flush()

    def end(self):
        if self.tty:
            sys.stderr.write("\n")
            sys.stderr.flush()
