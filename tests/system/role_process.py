"""Shared by the system tests of the role executables' process contract
(cooperrisk/cli/node_process.hpp): start a role, wait for its ready line with a
deadline, stop it with a signal and collect its exit code and output."""
import signal
import subprocess
import threading
import time


class Role:
    """One running role process. stderr is read on a thread so the ready line can be
    waited for while the process runs; stdout is collected at the end."""

    def __init__(self, cmd):
        self.cmd = [str(c) for c in cmd]
        self.proc = subprocess.Popen(self.cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.stderr_lines = []
        self._ready = threading.Event()
        self._reader = threading.Thread(target=self._read_stderr, daemon=True)
        self._reader.start()
        self.stdout = ""

    def _read_stderr(self):
        for line in self.proc.stderr:
            self.stderr_lines.append(line)
            if ": ready: " in line:
                self._ready.set()

    def wait_ready(self, deadline_s):
        """True once the ready line arrived; False after deadline_s or if the process ended first."""
        end = time.monotonic() + deadline_s
        while time.monotonic() < end:
            if self._ready.wait(timeout=0.05):
                return True
            if self.proc.poll() is not None:
                self._reader.join(timeout=5)
                return self._ready.is_set()
        return False

    def stop(self, sig=signal.SIGTERM, deadline_s=15.0):
        """Sends `sig`; returns the exit code, or None when the process outlived deadline_s
        (it is then killed)."""
        self.proc.send_signal(sig)
        return self.wait(deadline_s)

    def wait(self, deadline_s):
        """Waits for the process to end by itself; returns the exit code (None on timeout)."""
        # stderr belongs to the reader thread; the roles print one summary line on stdout.
        try:
            self.proc.wait(timeout=deadline_s)
            code = self.proc.returncode
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            code = None
        self.stdout = self.proc.stdout.read()
        self.proc.stdout.close()
        self._reader.join(timeout=5)
        return code

    @property
    def stderr(self):
        return "".join(self.stderr_lines)
