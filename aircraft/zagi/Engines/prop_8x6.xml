<?xml version="1.0"?>
<!-- ASSUMED: a 8x6 in two-blade propeller. C_T and C_P against advance ratio J are smoothed,
     plausible values shaped like published wind-tunnel data of small propellers of pitch about 0.75-0.8 diameters, the same shape as the mav85 5x4 file
     (UIUC propeller database style), not a measured data set. -->
<propeller name="8x6 in" version="1.1">
  <ixx unit="KG*M2"> 2.6e-5 </ixx>  <!-- about 8 g of blade: (1/12) m D^2 -->
  <diameter unit="IN"> 8.0 </diameter>
  <numblades> 2 </numblades>
  <constspeed> 0 </constspeed>
  <table name="C_THRUST" type="internal">
    <tableData>
      0.00  0.110
      0.10  0.105
      0.20  0.095
      0.30  0.083
      0.40  0.068
      0.50  0.051
      0.60  0.032
      0.70  0.012
      0.80 -0.010
      1.00 -0.050
    </tableData>
  </table>
  <table name="C_POWER" type="internal">
    <tableData>
      0.00  0.060
      0.10  0.059
      0.20  0.056
      0.30  0.052
      0.40  0.046
      0.50  0.038
      0.60  0.028
      0.70  0.016
      0.80  0.004
      1.00 -0.015
    </tableData>
  </table>
</propeller>
