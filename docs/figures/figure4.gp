set terminal svg size 925,620 dynamic noenhanced font 'sans,12'
set output 'figure4.svg'
set linetype 1 lc rgb '#0072B2' dashtype 1
set linetype 2 lc rgb '#D55E00' dashtype 1
set linetype 3 lc rgb '#009E73' dashtype 1
set linetype 4 lc rgb '#CC79A7' dashtype 1
set linetype 5 lc rgb '#E69F00' dashtype 1
set title 'Figure 4: VPG with and without baseline'
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key outside below maxcols 1
set grid
set logscale x
set xrange [20:*]
set xtics add ('0' 25)
set style fill transparent solid 0.2 noborder
plot 'figure4.dat' index 0 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 1 notitle, 'figure4.dat' index 0 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 1 title 'Table II: VPG-GD with the optimal baseline, alpha = 0.2 ...', \
     'figure4.dat' index 1 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 2 notitle, 'figure4.dat' index 1 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 2 title 'Table II, matched: VPG-GD with the optimal baseline, alpha = 0.2 ...', \
     'figure4.dat' index 2 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 3 notitle, 'figure4.dat' index 2 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 3 title 'Table II, matched: VPG-GD without baseline, alpha = 0.03, step_mean scaling', \
     'figure4.dat' index 3 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 4 notitle, 'figure4.dat' index 3 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 4 title 'Table II: VPG-Rprop with the optimal baseline', \
     'figure4.dat' index 4 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 5 notitle, 'figure4.dat' index 4 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 5 title 'Table II: VPG-Rprop without baseline'
