# gnuplot script written by `tileshade study`; run in this directory.
set terminal pngcairo size 1100,700 font "sans,10"
set datafile separator whitespace
set output "study.png"
set title "Speed for accuracy: each knob on its own vs the exact frame"
set xlabel "frame time, ms (median)"
set ylabel "RMSE of the final image vs exact (log; 1e-9 = bit-identical)"
set logscale y
set grid
set key top right
plot "study_points.dat" using 1:2 with points pt 7 ps 1.2 lc rgb "#3070b0" title "variant", \
     "" using 1:2:3 with labels offset 0.8,0.6 left font "sans,8" notitle, \
     "study_frontier.dat" using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb "#d04020" title "Pareto frontier"

set output "tess_curve.png"
set datafile separator ","
set multiplot layout 1,2 title "Magic sphere: geometric error vs tessellation factor and vs time"
set title "radial error vs F"
set xlabel "tessellation factor F"
set ylabel "radial error / radius"
set logscale xy
plot "tess_curve.csv" using 1:5 skip 1 with linespoints pt 7 title "max", \
     "" using 1:6 skip 1 with linespoints pt 5 title "RMS"
set title "radial error vs time of the two sphere passes"
set xlabel "sphere passes, ms (median)"
unset logscale x
plot "tess_curve.csv" using 7:5 skip 1 with linespoints pt 7 title "max", \
     "" using 7:6 skip 1 with linespoints pt 5 title "RMS", \
     "" using 7:5:1 skip 1 with labels offset 1,0.5 font "sans,8" notitle
unset multiplot
