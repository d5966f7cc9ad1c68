set terminal svg size 1051,640 dynamic noenhanced font 'sans,12'
set output 'figure6.svg'
set linetype 1 lc rgb '#0072B2' dashtype 1
set linetype 2 lc rgb '#D55E00' dashtype 1
set linetype 3 lc rgb '#009E73' dashtype 1
set linetype 4 lc rgb '#CC79A7' dashtype 1
set linetype 5 lc rgb '#E69F00' dashtype 1
set linetype 6 lc rgb '#56B4E9' dashtype 1
set title 'Figure 6: learning from zero initial gains'
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key outside below maxcols 1
set grid
set logscale x
set xrange [20:*]
set xtics add ('0' 25)
set style fill transparent solid 0.2 noborder
plot 'figure6.dat' index 0 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 1 notitle, 'figure6.dat' index 0 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 1 title 'Table V / Figure 6: FD-Rprop from zero initial gains, delta_max = 50 and Delta_min = 0.1', \
     'figure6.dat' index 1 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 2 notitle, 'figure6.dat' index 1 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 2 title 'Table V: FD-Rprop from zero initial gains with the standard parameters (delta_max = 2 ...', \
     'figure6.dat' index 2 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 3 notitle, 'figure6.dat' index 2 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 3 title 'Table V: FD-GD from zero initial gains, alpha = 0.001', \
     'figure6.dat' index 3 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 4 notitle, 'figure6.dat' index 3 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 4 title 'Table V: VPG-Rprop from zero initial gains', \
     'figure6.dat' index 4 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 5 notitle, 'figure6.dat' index 4 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 5 title 'Table V: ENAC-GD from zero initial gains, alpha = 0.01', \
     'figure6.dat' index 5 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 6 notitle, 'figure6.dat' index 5 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 6 title 'Table V: ENAC-Rprop from zero initial gains'
