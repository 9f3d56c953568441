<?xml version="1.0"?>
<!-- ASSUMED: a 28 mm outrunner of about 1400 rpm/V on a 3S battery, plausible catalogue
     values for a 1.5 kg foam wing (Beard and McLain model thrust with a simple formula
     instead of a motor and propeller). -->
<brushless_dc_motor name="zagi motor">
  <velocityconstant> 1400 </velocityconstant>
  <coilresistance unit="OHMS"> 0.08 </coilresistance>
  <noloadcurrent unit="AMPERES"> 0.8 </noloadcurrent>
  <maxvolts unit="VOLTS"> 11.1 </maxvolts>
</brushless_dc_motor>
