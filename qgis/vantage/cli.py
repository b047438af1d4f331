"""Finding and running the vantage CLI: VANTAGE_BIN, then the provider setting, then PATH.

The run streams the CLI's stderr: `tracing N %` lines (VANTAGE_PROGRESS=lines) drive the progress
bar, the last `vantage: error: ...` line is the algorithm's error, and a cancel kills the process.
"""
import os
import queue
import re
import shutil
import subprocess
import threading

from qgis.core import QgsProcessingException

SETTING = "VANTAGE_BIN"
_PROGRESS = re.compile(r"tracing\s+(\d+)\s*%")

try:  # the Processing options page (absent in a bare qgis_process without the processing plugin)
    from processing.core.ProcessingConfig import ProcessingConfig, Setting
except ImportError:  # pragma: no cover
    ProcessingConfig = None


def register_setting():
    if ProcessingConfig is None:
        return
    ProcessingConfig.addSetting(Setting("vantage", SETTING, "vantage executable (empty: VANTAGE_BIN, then PATH)", "",
                                        valuetype=Setting.FILE))
    ProcessingConfig.readSettings()


def remove_setting():
    if ProcessingConfig is not None:
        ProcessingConfig.removeSetting(SETTING)


def binary():
    """The vantage executable, or a QgsProcessingException saying where it was looked for."""
    candidates = [os.environ.get("VANTAGE_BIN", "")]
    if ProcessingConfig is not None:
        candidates.append(ProcessingConfig.getSetting(SETTING) or "")
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
        if c:
            raise QgsProcessingException(f"vantage executable '{c}' not found or not executable")
    found = shutil.which("vantage")
    if not found:
        raise QgsProcessingException(
            "vantage executable not found: set VANTAGE_BIN, the provider's setting "
            "(Processing > Options > Providers > vantage) or put vantage on PATH")
    return found


def run(args, feedback):
    """Runs `vantage args...`; returns its stdout. Raises QgsProcessingException with the CLI's message."""
    cmd = [binary()] + [str(a) for a in args]
    feedback.pushCommandInfo(" ".join(cmd))
    env = dict(os.environ, VANTAGE_PROGRESS="lines")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    lines = queue.Queue()
    # stderr read on a thread, so that a cancel is seen while the CLI is silent.
    reader = threading.Thread(target=lambda: [lines.put(x) for x in proc.stderr], daemon=True)
    reader.start()
    stdout = []
    out_reader = threading.Thread(target=lambda: stdout.append(proc.stdout.read()), daemon=True)
    out_reader.start()
    errors, seen = [], []
    while True:
        if feedback.isCanceled():
            proc.kill()
            proc.wait()
            raise QgsProcessingException("vantage: canceled")
        try:
            line = lines.get(timeout=0.1).rstrip("\n")
        except queue.Empty:
            if proc.poll() is not None and not reader.is_alive() and lines.empty():
                break
            continue
        m = _PROGRESS.search(line)
        if m:
            feedback.setProgress(int(m.group(1)))
        elif line.strip():
            seen.append(line)
            if line.startswith("vantage: error:"):
                errors.append(line[len("vantage: error:"):].strip())
            else:
                feedback.pushInfo(line)
    out_reader.join()
    code = proc.wait()
    out = stdout[0] if stdout else ""
    for line in out.splitlines():
        feedback.pushInfo(line)
    if code != 0:
        message = errors[-1] if errors else (seen[-1] if seen else f"exit status {code}")
        raise QgsProcessingException(message)
    return out
