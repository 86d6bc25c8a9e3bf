"""Shutdown (of clients and device heads), churn, many subscribers, a pose flood, line noise and
interrupted recordings, against the real daemon: small runs of tests/reliability/scenarios.py
(make reliability runs them full size).

Bounds are behavioural and generous, for a loaded 2-core machine: counters match exactly, the fd
count comes back to within FD_SLACK of where it was, RSS grows by less than the stated MiB."""

import signal
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "reliability"))

import scenarios  # noqa: E402

FD_SLACK = 4  # descriptors the daemon may hold beyond its start after churn (a listener's pause, ...)
CHURN_RSS_MIB = 64  # growth allowed over 200 cycles after warm-up: no per-connection leak of a 512 kB frame
SUBSCRIBER_RSS_MIB = 128  # 32 queues of client_queue (4) frames of 64 kB are 8 MiB; a stalled one is bounded too


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_a_signal_stops_the_daemon_cleanly(sonarsimd, tmp_path, sig):
    r = scenarios.shutdown(sonarsimd, tmp_path, sig)
    assert r["exit_status"] == 0 and r["said_stopping"], r
    assert r["pty_link_before"] and not r["pty_link_after"], r
    # The frame being written when the signal came is finished: the stream ends between frames.
    assert r["frames_received"] >= 1 and r["partial_frame_bytes"] == 0 and not r["connection_reset"], r


def test_a_signal_lets_a_device_head_finish_its_message_then_ends_with_eof(sonarsimd, tmp_path):
    r = scenarios.head_shutdown(sonarsimd, tmp_path)
    assert r["exit_status"] == 0 and r["said_stopping"] and not r["gave_up"], r
    # Whatever was being written is finished, what was queued behind it dropped, then a FIN.
    assert r["messages_received"] >= 1 and r["partial_message_bytes"] == 0 and not r["connection_reset"], r
    assert r["shapes"] == [(512, 1000)], r


def test_a_killed_recording_reads_up_to_its_last_whole_frame(sonarsimd, tmp_path):
    for trial in range(2):
        r = scenarios.recording_interrupted(sonarsimd, tmp_path, signal.SIGKILL, name=f"kill{trial}")
        assert r["exit_status"] == -signal.SIGKILL, r
        assert r["frames_in_file"] >= 3 and r["frames_read"] == r["frames_in_file"], r
        # A frame cut short is skipped with a warning, and only then.
        assert r["truncation_warnings"] == (1 if r["bytes_after_last_frame"] else 0), r


def test_a_terminated_recording_is_complete(sonarsimd, tmp_path):
    r = scenarios.recording_interrupted(sonarsimd, tmp_path, signal.SIGTERM)
    assert r["exit_status"] == 0, r
    assert r["bytes_after_last_frame"] == 0 and r["truncation_warnings"] == 0, r
    assert r["frames_read"] == r["frames_in_file"] >= 3, r
    assert r["said"].startswith(f"recorded {r['frames_in_file']} frames, "), r


def test_line_noise_costs_only_the_frames_it_hits_and_is_counted(sonarsimd, tmp_path):
    r = scenarios.line_noise(sonarsimd, tmp_path, frames=300)
    assert r["noise_bytes"] > 5000 and r["bursts_into_frames"] > 10, r
    # Every frame no burst ran into is answered, in order; each damaged piece gets an Error, and the
    # daemon's Stats count them for the line.
    assert r["reply_ids"] == [i for i in range(1, 301) if i not in r["hit_ids"]] and r["replies_ok"]
    assert r["errors_received"] == r["expected_errors"] == r["errors_in_stats"], r
    assert set(r["error_codes"]) <= {"ERROR_CODE_BAD_MAGIC", "ERROR_CODE_BAD_CRC", "ERROR_CODE_UNSUPPORTED_VERSION"}


def test_client_churn_leaves_no_descriptors_or_memory_behind(sonarsimd):
    r = scenarios.churn(sonarsimd, cycles=200)
    assert r["connections_counted"] == 200 and r["clients_left"] == 1, r
    assert r["fds_after"] <= r["fds_before"] + FD_SLACK, r
    assert r["rss_after_kib"] - r["rss_before_kib"] < CHURN_RSS_MIB * 1024, r
    assert r["observer_ping_shape"] == [256, 500]


def test_a_stalled_subscriber_among_32_loses_only_its_own_frames(sonarsimd):
    r = scenarios.subscribers(sonarsimd, count=32, seconds=6.0)
    # Each reader got exactly what the daemon says it sent it, and frames while it streamed.
    for reader in r["readers"]:
        assert reader["received"] == reader["frames_sent"] > 0, reader
    assert r["reader_rate_min"] > 0, r
    # The stalled one's frames are dropped and counted; the daemon's total includes them.
    assert r["stalled_frames_dropped"] > 0, r
    assert r["frames_dropped_total"] == r["stalled_frames_dropped"] + sum(x["frames_dropped"] for x in r["readers"])
    assert r["rss_during_kib"] - r["rss_before_kib"] < SUBSCRIBER_RSS_MIB * 1024, r


def test_a_pose_flood_does_not_starve_rendering(sonarsimd):
    r = scenarios.pose_flood(sonarsimd, rate=10000.0, seconds=3.0)
    # How many the sender gets out (it aims at 10 kHz) is the machine's: make reliability reports the rate.
    assert r["poses_sent"] > 0, r
    # Pings and the stream went on during the flood, and the flood's last pose is the one in force.
    assert r["flooded"]["lockstep_per_s"] > 0 and r["flooded"]["stream_per_s"] > 0, r
    assert r["last_ping_z"] == pytest.approx(r["last_pose_z"], abs=1e-6), r
