"""Configuration of :class:`~graspopt.execution.modbus.ModbusGripper`: analog scalings, 32-bit register words
and the ``modbus://HOST:PORT[?...]`` URL (see :mod:`graspopt.execution.modbus` for the register map)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from urllib.parse import parse_qs, urlsplit

from graspopt._validate import positive
from graspopt.errors import InvalidInput

__all__ = ["AnalogScale", "PRESSURE_SCALE", "VACUUM_SCALE", "ModbusConfig", "split32", "join32", "DEFAULT_STEPS_PER_M"]

DEFAULT_STEPS_PER_M = 100_000.0  # 0.01 mm per step


def split32(value: int) -> tuple[int, int]:
    """Signed 32-bit integer → (upper, lower) 16-bit register words."""
    v = int(value) & 0xFFFFFFFF
    return (v >> 16) & 0xFFFF, v & 0xFFFF


def join32(upper: int, lower: int) -> int:
    """(upper, lower) 16-bit words → signed 32-bit integer."""
    v = ((upper & 0xFFFF) << 16) | (lower & 0xFFFF)
    return v - (1 << 32) if v & 0x80000000 else v


@dataclass(frozen=True)
class AnalogScale:
    """Linear scaling of an analog channel: ``counts`` 0..``full`` ↔ ``lo``..``hi`` [Pa]."""

    lo: float
    hi: float
    full: int = 65535

    def to_si(self, counts: int) -> float:
        """Counts → Pa."""
        return self.lo + (self.hi - self.lo) * (counts / self.full)

    def to_counts(self, value: float, default: int | None = None) -> int:
        """Pa → counts, clamped to [0, full]; NaN gives ``default`` (or raises InvalidInput)."""
        if not math.isfinite(value):
            if default is None:
                raise InvalidInput(f"analog value {value!r} is not finite", value=value)
            return default
        c = round((value - self.lo) / (self.hi - self.lo) * self.full)
        return min(max(c, 0), self.full - 1)  # full = 0xFFFF is reserved for "open wire"

    @property
    def resolution(self) -> float:
        """Pa per count."""
        return (self.hi - self.lo) / self.full


PRESSURE_SCALE = AnalogScale(-100e3, 100e3)
VACUUM_SCALE = AnalogScale(0.0, 101.325e3)


@dataclass(frozen=True)
class ModbusConfig:
    """Connection and scaling of a :class:`ModbusGripper` (SI; see the module docstring)."""

    host: str = "127.0.0.1"
    port: int = 502
    period: float = 0.01  # [s]
    timeout: float = 0.5  # [s] per request
    drive_units: tuple[int, int] = (1, 2)
    io_unit: int = 3
    directions: tuple[int, int] = (1, 1)  # +1/−1: the drive's positive direction closes / opens that finger
    steps_per_m: float = DEFAULT_STEPS_PER_M
    accel: float = 0.5  # [m/s²]
    current: float = 1.0  # fraction of rated current
    pressure_scale: AnalogScale = PRESSURE_SCALE
    vacuum_scale: AnalogScale = VACUUM_SCALE
    io_rate: float | None = None  # [Hz] if set, sample t = I/O counter / io_rate (device clock)

    def __post_init__(self) -> None:
        positive(self.period, "period", "s")
        positive(self.timeout, "timeout", "s")
        if not 0 < self.port < 65536:
            raise InvalidInput(f"port = {self.port!r}: expected 1..65535", key="port", value=self.port)
        if any(d not in (1, -1) for d in self.directions):
            raise InvalidInput(f"directions = {self.directions!r}: expected +1/-1 each", key="directions")
        if not 0 < self.current <= 1:
            raise InvalidInput(f"current = {self.current!r}: expected in (0, 1]", key="current")

    @classmethod
    def from_url(cls, url: str, **overrides) -> ModbusConfig:
        """``modbus://HOST:PORT[?period=0.01&timeout=0.5]`` → config (query values in SI). InvalidInput naming
        the URL and the part that is wrong (host, port 1..65535, an option and its range)."""

        def bad(why: str) -> InvalidInput:
            return InvalidInput(f"--driver {url!r}: {why}", key="--driver", value=url, expected="modbus://HOST:PORT")

        try:
            parts = urlsplit(url)
        except ValueError as e:
            raise bad(f"not a URL ({e})") from None
        if parts.scheme != "modbus" or not parts.hostname:
            raise bad("expected modbus://HOST:PORT")
        try:
            port = parts.port
        except ValueError:
            raise bad(f"port {parts.netloc.rpartition(':')[2]!r}: expected an integer in 1..65535") from None
        if port is not None and not 0 < port < 65536:
            raise bad(f"port {port}: expected an integer in 1..65535")
        kw: dict = {"host": parts.hostname, "port": port or 502}
        for key, vals in parse_qs(parts.query, keep_blank_values=True).items():
            if key not in _URL_OPTIONS:
                raise bad(f"unknown option {key!r} (expected {', '.join(_URL_OPTIONS)})")
            lo, hi, unit = _URL_OPTIONS[key]
            try:
                v = float(vals[-1])
            except ValueError:
                raise bad(f"{key}={vals[-1]!r} is not a number") from None
            if not (math.isfinite(v) and lo < v <= hi):
                raise bad(f"{key}={vals[-1]}: expected a number in ({lo:g}, {hi:g}] {unit}")
            kw[key] = v
        kw.update(overrides)
        return cls(**kw)


#: URL query options of :meth:`ModbusConfig.from_url`: (exclusive low, high, unit)
_URL_OPTIONS = {
    "period": (0.0, 10.0, "s"),
    "timeout": (0.0, 60.0, "s"),
    "steps_per_m": (0.0, 1e9, "steps/m"),
    "accel": (0.0, 100.0, "m/s²"),
    "io_rate": (0.0, 1e7, "Hz"),
}
