"""Real sensors and their stand-ins: serial boards, I2C chips (real or emulated), the simulator.

``open_source(spec)`` gives a :class:`Source` for "auto", "sim[:BOARD]", "serial:PORT[@BAUD]",
"i2c:BUS:CHIP" or "i2c-sim:CHIP"; see :mod:`imukit.hw.open`. The line protocol of the
serial boards is in :mod:`imukit.hw.protocol`; the chip drivers in :mod:`imukit.hw.drivers`.
"""

from imukit.hw.open import open_source
from imukit.hw.source import EmulatedI2CSource, I2CSource, SimSource, Source

__all__ = ["EmulatedI2CSource", "I2CSource", "SimSource", "Source", "open_source"]
