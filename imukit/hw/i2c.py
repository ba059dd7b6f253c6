"""I2C access: a small bus interface, the real bus (smbus2, Linux) and register access with retries.

A *bus* is anything with the three smbus2 calls the drivers use::

    read_byte_data(address, register) -> int
    write_byte_data(address, register, value) -> None
    read_i2c_block_data(address, register, length) -> list[int]

:class:`SMBusBus` is the real one (``/dev/i2c-N`` on a Raspberry Pi); smbus2 is imported only
when it is opened, so the rest of imukit runs on Windows and macOS. The emulated chips live on
:class:`imukit.hw.emulated.FakeBus`, which has the same three calls.
"""

from __future__ import annotations

import glob
import os
import time
from typing import Protocol

from imukit.errors import DeviceError


class Bus(Protocol):
    """The part of smbus2.SMBus the drivers use."""

    def read_byte_data(self, address: int, register: int) -> int: ...

    def write_byte_data(self, address: int, register: int, value: int) -> None: ...

    def read_i2c_block_data(self, address: int, register: int, length: int) -> list[int]: ...


def bus_numbers() -> list[int]:
    """The I2C buses this machine has (``/dev/i2c-N``); empty on Windows, macOS, most PCs."""
    out = []
    for path in glob.glob("/dev/i2c-*"):
        tail = path.rsplit("-", 1)[-1]
        if tail.isdigit():
            out.append(int(tail))
    return sorted(out)


class SMBusBus:
    """A real I2C bus through smbus2 (``/dev/i2c-<number>``)."""

    def __init__(self, number: int):
        self.number = number
        path = f"/dev/i2c-{number}"
        if not os.path.exists(path):
            have = ", ".join(str(n) for n in bus_numbers())
            raise DeviceError(
                f"there is no I2C bus {number} ({path} is missing; buses here: {have or 'none'}); "
                "on a Raspberry Pi enable I2C with raspi-config, or use --source i2c-sim:CHIP",
                ru=f"шины I2C {number} нет ({path} отсутствует; "
                f"{'здесь есть шины: ' + have if have else 'шин I2C здесь нет'}); "
                "на Raspberry Pi включите I2C в raspi-config или используйте --source i2c-sim:CHIP",
            )
        try:
            import smbus2
        except ImportError:
            raise DeviceError(
                "reading I2C needs the smbus2 package: pip install smbus2",
                ru="для чтения I2C нужен пакет smbus2: pip install smbus2",
            ) from None
        try:
            self._bus = smbus2.SMBus(number)
        except PermissionError:
            raise DeviceError(
                f"no permission to open {path}; add yourself to the i2c group (sudo adduser $USER i2c) and log in again",
                ru=f"нет прав на открытие {path}; добавьте себя в группу i2c (sudo adduser $USER i2c) и войдите заново",
            ) from None
        except OSError as exc:
            raise DeviceError(
                f"cannot open {path} ({exc}); check that I2C is enabled",
                ru=f"не удаётся открыть {path} ({exc}); проверьте, что I2C включён",
            ) from None

    def read_byte_data(self, address: int, register: int) -> int:
        return self._bus.read_byte_data(address, register)

    def write_byte_data(self, address: int, register: int, value: int) -> None:
        self._bus.write_byte_data(address, register, value)

    def read_i2c_block_data(self, address: int, register: int, length: int) -> list[int]:
        return self._bus.read_i2c_block_data(address, register, length)

    def close(self) -> None:
        self._bus.close()

    def __str__(self) -> str:
        return f"I2C bus {self.number}"


class Registers:
    """Register access to one chip at one address, retrying a failed transfer.

    A bus ``OSError`` (EIO, EREMOTEIO: a NACK, a glitch on a long cable) is retried
    ``retries`` times, ``retry_delay_s`` apart; if it still fails, a DeviceError names the
    chip, the address, the register and the cause, and says what to check.
    """

    def __init__(
        self, bus: Bus, address: int, chip: str, retries: int = 3, retry_delay_s: float = 0.002
    ):
        self.bus = bus
        self.address = address
        self.chip = chip
        self.retries = retries
        self.retry_delay_s = retry_delay_s
        self.retried = 0
        """How many transfers needed a retry (reported in the recording's metadata)."""

    def _do(self, what: str, register: int, fn, *args):
        last: OSError | None = None
        for attempt in range(self.retries + 1):
            try:
                return fn(self.address, register, *args)
            except OSError as exc:
                if isinstance(exc, DeviceError):
                    raise
                last = exc
                if attempt < self.retries:
                    self.retried += 1
                    time.sleep(self.retry_delay_s * (attempt + 1))
        raise DeviceError(
            f"{self.chip} at address 0x{self.address:02X} on {self.bus}: {what} register 0x{register:02X} "
            f"failed {self.retries + 1} times ({last.strerror or last}); check the wiring, the address and the pull-ups",
            ru=f"{self.chip} по адресу 0x{self.address:02X} на {self.bus}: {what} регистра 0x{register:02X} "
            f"не удалось {self.retries + 1} раз ({last.strerror or last}); проверьте провода, адрес и подтягивающие резисторы",
        )

    def read(self, register: int) -> int:
        """One byte."""
        return int(self._do("reading", register, self.bus.read_byte_data)) & 0xFF

    def read_block(self, register: int, length: int) -> list[int]:
        """``length`` bytes starting at ``register`` (the chip's auto-increment)."""
        data = self._do("reading", register, self.bus.read_i2c_block_data, length)
        if len(data) != length:
            raise DeviceError(
                f"{self.chip} at 0x{self.address:02X}: asked for {length} bytes at 0x{register:02X}, got {len(data)}"
            )
        return [int(b) & 0xFF for b in data]

    def write(self, register: int, value: int) -> None:
        self._do("writing", register, self.bus.write_byte_data, value & 0xFF)

    def update(self, register: int, mask: int, value: int) -> None:
        """Read-modify-write: set the bits under ``mask`` to ``value`` (already shifted)."""
        old = self.read(register)
        self.write(register, (old & ~mask) | (value & mask))


def s16(lo: int, hi: int) -> int:
    """Two bytes as a signed 16-bit number (two's complement)."""
    v = (hi << 8) | lo
    return v - 65536 if v & 0x8000 else v


def u16(lo: int, hi: int) -> int:
    return (hi << 8) | lo
