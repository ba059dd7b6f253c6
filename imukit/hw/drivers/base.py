"""What every chip driver shares: identification by the ID register, configuration, reading in SI."""

from __future__ import annotations

import time

from imukit.errors import DeviceError
from imukit.hw.i2c import Bus, Registers

# IDs other chips answer with at the same register: a hint when the ID is wrong.
KNOWN_IDS_RU = {
    ("bmp280", 0x60): "BME280 (регистры BMP280 плюс влажность)",
    ("bmp280", 0x55): "BMP180/BMP085 (другая карта регистров)",
    ("icm20948", 0xE0): "ICM-20649 (без магнитометра)",
    ("adxl345", 0xE6): "ADXL344 или ADXL346 (укажите микросхему adxl344)",
    ("adxl344", 0xE5): "ADXL345 или ADXL343 (укажите микросхему adxl345)",
    (
        "i3g4250d",
        0xD4,
    ): "L3GD20 или L3G4200D (та же карта регистров: читать как i3g4250d на свой страх и риск)",
    ("mpu6050", 0x98): "микросхема семейства ICM-20689/20602",
    ("lps331ap", 0xBD): "LPS25H (другие масштаб и регистры)",
}
KNOWN_IDS = {
    ("bmp280", 0x60): "a BME280 (it has the BMP280's registers plus humidity)",
    ("bmp280", 0x55): "a BMP180/BMP085 (a different register map)",
    ("bmp280", 0x61): "a BME680",
    ("mpu6050", 0x70): "an MPU-6500",
    ("mpu6050", 0x71): "an MPU-9250",
    ("mpu6050", 0x73): "an MPU-9255",
    ("mpu6050", 0x98): "an ICM-20689/20602 family part",
    ("icm20948", 0xE0): "an ICM-20649 (no magnetometer)",
    ("adxl345", 0xE6): "an ADXL344 or ADXL346 (use chip adxl344)",
    ("adxl344", 0xE5): "an ADXL345 or ADXL343 (use chip adxl345)",
    (
        "i3g4250d",
        0xD4,
    ): "an L3GD20 or L3G4200D (same register map: read as i3g4250d at your own risk)",
    ("i3g4250d", 0xD7): "an L3GD20H",
    ("lps331ap", 0xBD): "an LPS25H (different scale and registers)",
}


class Driver:
    """A chip on an I2C bus.

    Subclasses set ``chip``, ``title``, ``datasheet`` (title and document number), ``addresses``
    (default first), ``id_register``, ``expected_id`` and ``channels``, and implement
    ``configure()`` and ``read()``. ``start()`` identifies, then configures.
    ``read()`` returns ``{channel: value}`` in SI: triads as (x, y, z) tuples in the chip's
    printed axes, scalars as floats.
    """

    chip = ""
    title = ""
    datasheet = ""
    addresses: tuple[int, ...] = ()
    id_register = 0x00
    expected_id: int | tuple[int, ...] = 0
    channels: tuple[str, ...] = ()

    def __init__(self, bus: Bus, address: int | None = None, **config):
        self.bus = bus
        self.address = self.addresses[0] if address is None else int(address)
        self.regs = Registers(bus, self.address, self.title or self.chip)
        self.config = dict(config)
        unknown = set(config) - set(self.defaults())
        if unknown:
            raise DeviceError(
                f"{self.title}: unknown setting(s) {', '.join(sorted(unknown))}; known: {', '.join(self.defaults())}"
            )
        self.settings = {**self.defaults(), **config}
        self.started = False

    @classmethod
    def defaults(cls) -> dict:
        """The configuration keys and their default values."""
        return {}

    def identify(self) -> int:
        """Read the ID register; raise DeviceError naming the chip, expected and read ID."""
        got = self.regs.read(self.id_register)
        want = self.expected_id if isinstance(self.expected_id, tuple) else (self.expected_id,)
        if got not in want:
            hint = KNOWN_IDS.get((self.chip, got))
            hint_ru = KNOWN_IDS_RU.get((self.chip, got)) or (hint or "").removeprefix(
                "an "
            ).removeprefix("a ")
            exp = " or ".join(f"0x{w:02X}" for w in want)
            raise DeviceError(
                f"the chip at address 0x{self.address:02X} is not a {self.title}: its ID register 0x{self.id_register:02X} "
                f"reads 0x{got:02X}, a {self.title} reads {exp}"
                + (f"; it looks like {hint}" if hint else "; check the chip name and the address"),
                ru=f"микросхема по адресу 0x{self.address:02X} — не {self.title}: её регистр ID 0x{self.id_register:02X} "
                f"читается как 0x{got:02X}, а у {self.title} он {exp}"
                + (
                    f"; похоже, это {hint_ru}"
                    if hint
                    else "; проверьте название микросхемы и адрес"
                ),
            )
        return got

    @classmethod
    def probe(cls, bus: Bus, address: int) -> bool:
        """True when a chip of this kind answers at ``address`` (used by ``imukit devices``)."""
        regs = Registers(bus, address, cls.title, retries=0)
        want = cls.expected_id if isinstance(cls.expected_id, tuple) else (cls.expected_id,)
        try:
            return regs.read(cls.id_register) in want
        except (OSError, DeviceError):
            return False

    def start(self) -> Driver:
        """Identify and configure; returns self."""
        self.identify()
        self.configure()
        self.started = True
        return self

    @property
    def channels_present(self) -> tuple[str, ...]:
        """The channels ``read()`` returns with this configuration."""
        return self.channels

    def configure(self) -> None:
        raise NotImplementedError

    def read(self) -> dict:
        raise NotImplementedError

    @property
    def rate_hz(self) -> float:
        """The configured output data rate, Hz."""
        return float(self.settings.get("rate_hz", 0.0))

    def update_rates(self) -> dict[str, float]:
        """How often the chip refreshes each sensor channel, Hz, as configured: reading it
        faster returns the same value again."""
        rate = self.rate_hz
        return {c: rate for c in self.channels_present if c != "temp"} if rate > 0 else {}

    def describe(self) -> dict:
        """Facts for the recording's metadata: chip, address, configuration, sensitivities."""
        return {
            "chip": self.chip,
            "address": f"0x{self.address:02X}",
            "datasheet": self.datasheet,
            **self.settings,
            "update_rates_hz": {c: round(r, 3) for c, r in self.update_rates().items()},
            **self.scales(),
        }

    def scales(self) -> dict:
        """The configured sensitivities (SI per LSB), for the metadata."""
        return {}

    def pause(self, seconds: float) -> None:
        """Wait for the chip (reset, mode switch); on a FakeBus (``instant``) no wait is needed."""
        if not getattr(self.bus, "instant", False):
            time.sleep(seconds)


def pick(table: dict, value, what: str, chip: str):
    """Choose a configuration code: ``table`` maps allowed values to codes."""
    if value not in table:
        allowed = ", ".join(str(k) for k in table)
        raise DeviceError(
            f"{chip}: {what} {value} is not available; choose one of {allowed}",
            ru=f"{chip}: {what} {value} недоступно; выберите одно из {allowed}",
        )
    return table[value]


def nearest(table: dict, value: float):
    """The allowed value closest to ``value`` (e.g. an output data rate) and its code."""
    key = min(table, key=lambda k: abs(float(k) - float(value)))
    return key, table[key]
